"""ermcsi.lyap and ermcsi.synthesize against closed forms and an independent numpy solve."""
import unittest

import numpy as np

import ermcsi


def kronecker_lyap(A, Q):
    """Aᵀ P + P A = −Q by the n² x n² Kronecker system in numpy (a second method)."""
    n = A.shape[0]
    op = np.kron(np.eye(n), A.T) + np.kron(A.T, np.eye(n))
    return np.linalg.solve(op, -Q.reshape(-1, order="F")).reshape(n, n, order="F")


class LyapTest(unittest.TestCase):
    def test_matches_kronecker_solve(self):
        A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-6.0, -11.0, -6.0]])  # poles -1, -2, -3
        Q = np.diag([1.0, 2.0, 3.0])
        P = ermcsi.lyap(A, Q)
        self.assertIsInstance(P, np.ndarray)
        self.assertEqual(P.shape, (3, 3))
        # Both solves are backward stable on a problem with condition ~1e2: 1e-12 relative.
        np.testing.assert_allclose(P, kronecker_lyap(A, Q), rtol=1e-12, atol=0)
        np.testing.assert_allclose(A.T @ P + P @ A, -Q, atol=1e-12 * np.abs(Q).max())

    def test_full_output_reports_accuracy(self):
        A = np.array([[0.0, 1.0], [-4.0, -4.0]])
        P, info = ermcsi.lyap(A, np.eye(2), full_output=True)
        # closed form for the companion matrix of s² + 4s + 4 with Q = I
        np.testing.assert_allclose(P, [[1.125, 0.125], [0.125, 0.15625]], rtol=1e-14)
        self.assertLess(info["relative_residual"], 1e-15)
        self.assertGreater(info["condition"], 1.0)
        self.assertEqual(info["condition_method"], "kronecker-svd")

    def test_errors_are_value_and_runtime_errors(self):
        with self.assertRaisesRegex(ValueError, "square|size"):
            ermcsi.lyap(np.ones((2, 3)), np.eye(2))
        with self.assertRaises(ValueError):
            ermcsi.lyap(np.eye(2), np.array([[1.0, 2.0], [0.0, 1.0]]))  # Q not symmetric
        with self.assertRaises(RuntimeError):
            ermcsi.lyap(np.array([[0.0]]), np.array([[1.0]]))  # λ + λ = 0: singular


class SynthesizeTest(unittest.TestCase):
    def test_default_is_the_paper_design(self):
        d = ermcsi.synthesize()
        self.assertTrue(d["spr"])
        self.assertTrue(d["all_checks_passed"])
        wn = 4.0 / 0.3
        C_E = d["C_E"]
        self.assertEqual(C_E.shape, (2, 4))
        # eq. (20) with ζ = d = 1
        self.assertAlmostEqual(C_E[0, 0] * wn, 1.0, places=13)
        self.assertAlmostEqual(C_E[0, 1] * wn * wn, 1.0, places=13)
        self.assertAlmostEqual(C_E[1, 2] * wn, 1.0, places=13)
        A, P, Q = d["Abar"], d["P"], d["Q"]
        np.testing.assert_allclose(A.T @ P + P @ A, -Q, atol=1e-10 * np.abs(Q).max())
        np.testing.assert_allclose(d["B_E"].T @ P, C_E, rtol=1e-12, atol=1e-15)  # eq. (15)
        self.assertIn("C_E", d["report"])

    def test_matlab_coefficients_and_matrices(self):
        d = ermcsi.synthesize(dof=1, coeffs=[1, 2, 100], q="identity")
        np.testing.assert_array_equal(d["Abar"], [[0.0, 1.0], [-100.0, -2.0]])
        np.testing.assert_allclose(d["P"], kronecker_lyap(d["Abar"], np.eye(2)), rtol=1e-12)
        A = np.array([[0.0, 1.0], [-4.0, -4.0]])
        e = ermcsi.synthesize(dof=1, abar=A, q=np.eye(2))
        np.testing.assert_array_equal(e["Abar"], A)
        np.testing.assert_allclose(e["P"], [[1.125, 0.125], [0.125, 0.15625]], rtol=1e-14)

    def test_invalid_input_raises_value_error_naming_the_field(self):
        for kwargs, field in [({"zeta": 0}, "zeta"), ({"settling_time": -1}, "settling_time"),
                              ({"dof": "two"}, "dof"), ({"coeffs": [2, 1]}, "coeffs"),
                              ({"abar": np.eye(2), "wn": 3}, "abar")]:
            with self.subTest(kwargs=kwargs):
                with self.assertRaisesRegex(ValueError, field):
                    ermcsi.synthesize(**kwargs)


if __name__ == "__main__":
    unittest.main()
