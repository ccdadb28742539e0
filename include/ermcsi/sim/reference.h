// Reference inputs r(t) of the reference model (eq. (6)): square wave, step, sine or constant per
// joint. The paper's (section IV-E): r1(t) = 1 for (t mod 2) < 1 else 0, r2(t) = r1(t − 0.5).
#pragma once

#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

enum class SignalKind { kSquare, kStep, kSine, kConstant };

/// Parses "square", "step", "sine", "constant"; the error names `field`.
Expected<SignalKind> parse_signal_kind(const std::string& text, const std::string& field);
std::string to_string(SignalKind kind);

/// One joint's reference, rad.
///  square:   t' = t − delay; t' < 0: offset − amplitude; else offset ± amplitude (high while
///            (t' mod period) < duty·period)
///  step:     offset for t < delay, offset + amplitude after
///  sine:     offset + amplitude sin(2π t'/period) for t' >= 0, offset before
///  constant: offset
struct JointReference {
  SignalKind kind = SignalKind::kSquare;
  double amplitude = 0.5;  ///< rad, finite
  double offset = 0.5;     ///< rad, finite
  double period = 2.0;     ///< s, (0, inf) (square, sine)
  double delay = 0.0;      ///< s, [0, inf)
  double duty = 0.5;       ///< fraction of the period spent high, (0, 1) (square)

  Status Validate(const std::string& field) const;
};

/// r(t) for all joints.
struct ReferenceSignal {
  std::vector<JointReference> joints;

  /// The paper's two-joint square wave (joint 2 delayed by a quarter period, 0.5 s).
  static ReferenceSignal paper();
  Status Validate(int dof) const;
  /// r_i(t). Right-continuous at discontinuities.
  double value(int joint, double t) const;
  void evaluate(double t, double* r) const;
  /// Sorted, unique times in (t0, t1) where some r_i jumps (square edges, step instants); the
  /// simulator restarts its integrator there.
  std::vector<double> breakpoints(double t0, double t1) const;
};

}  // namespace ermcsi
