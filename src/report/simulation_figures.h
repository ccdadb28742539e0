// The SVG figures of simulation runs (Figs. 5–9 style): joints and tracking error beside a zoom
// on the first seconds, applied torques, the adaptive gains K_P and K_F with units, commanded
// against applied torque around one switching episode, and Fig. 9's ε = 0 / 0.1 overlay.
// Shared by the single-run report and reports/paper/simulation.md.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/simulator.h"

namespace ermcsi {

/// Colour of joint j (0-based) in every simulation figure; the signal is told by its line style.
std::string joint_colour(int joint);

/// End of the zoom panels beside each full run, s: the first two reference periods.
constexpr double kZoomSeconds = 4.0;

/// r (dashed), θ̄ (dotted), θ (solid) per joint; the full run beside 0–kZoomSeconds.
std::string joints_figure(const SimulationResult& r, const std::string& title);
/// |θ̄ − θ| per joint on a log axis, full run beside the zoom.
std::string tracking_error_figure(const SimulationResult& r, const std::string& title);
/// Applied torque sat(u) per joint, full run beside the zoom; `limits` drawn as reference lines.
std::string torques_figure(const SimulationResult& r, const std::vector<double>& limits,
                           const std::string& title);
/// Entries of K_P (`which` = 0) or K_F (1), or of the integrator part of K_F (2), with units;
/// for MRAC eq. (3)'s δK − K on x, K_r + δK_r on r and δK_r's integrator part. Empty when the
/// run recorded no gains.
std::string gains_figure(const SimulationResult& r, int which, const std::string& title);

/// The 1 ms sample window [t0, t1] of joint `joint` with the most sign changes of u_cmd − u.
struct SwitchingWindow {
  double t0 = 0, t1 = 0;
  int changes = 0;
};
SwitchingWindow busiest_switching_window(const SimulationResult& r, int joint, double width);

/// Commanded u_cmd (cut at ±3 u_L) and applied sat(u) of `joint`, full run beside `window`.
std::string actuator_figure(const SimulationResult& r, int joint, double limit,
                            const SwitchingWindow& window, const std::string& title);

/// Fig. 9: ‖K_F‖_F of ε = ε0 = 0 and of 0.1 in two panels on the same log axis (the chattering
/// whole gains would hide each other overlaid), beside their integrator parts overlaid.
std::string windup_overlay_figure(const SimulationResult& eps0, const SimulationResult& eps01,
                                  const std::string& title);

}  // namespace ermcsi
