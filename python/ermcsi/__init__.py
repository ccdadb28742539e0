"""ermcsi: design, verify, simulate and tune the generalized Er-MCSI adaptive controller.

    lyap(A, Q)                 solve Aᵀ P + P A = −Q (eq. 14; MATLAB's lyap(A', Q))
    synthesize(**design)       the reference model, P and C_E (eqs. 14, 15, 20), with every check
    passivity_index(num, den)  ρ* = inf Re[1/G(jω)] of G = num/den (descending powers of s)
    check_filter(num, den)     the whole output-strict-passivity verdict of G
    simulate(...)              one closed-loop run: (trajectory arrays, metrics dict)
    tune(max_evals=...)        tune the default problem: tuned parameters and costs

Invalid input raises ValueError, any other failure RuntimeError, with the library's one-line
message. Each function's docstring gives its arguments, units and results.
"""
from ._ermcsi import (__version__, commit, lyap, synthesize, passivity_index, check_filter,
                      simulate, tune)

__all__ = ["lyap", "synthesize", "passivity_index", "check_filter", "simulate", "tune",
           "__version__", "commit"]
