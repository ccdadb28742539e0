// Markdown tables of simulation metrics, one table per kind of quantity, with the joint and unit
// in every column header: tracking-error integrals, peak errors and effort, the actuators
// (saturation, switching, torque variation), the adaptive gains, and the numerics.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/simulator.h"
#include "ermcsi/studies/paper_reproduction.h"

namespace ermcsi {

struct TableRun {
  std::string name;  ///< first column
  const SimulationResult* result = nullptr;
  std::vector<double> limits;  ///< torque limits u_L of the run, N m
  double settling_time = 0.0;  ///< t_s of the run's reference model, s (0: not shown)
};

std::string tracking_table(const std::vector<TableRun>& runs);
/// IAE of r − θ per joint (iae_against_reference) beside each run's t_s: unlike the IAE of θ̄ − θ
/// it does not change with the reference model, so runs on t_s 0.3 and 0.35 s compare (Fig. 7).
std::string reference_iae_table(const std::vector<TableRun>& runs);
std::string error_effort_table(const std::vector<TableRun>& runs);
std::string actuator_table(const std::vector<TableRun>& runs);
/// Runs without adaptive gains are left out; empty when none has gains.
std::string gains_table(const std::vector<TableRun>& runs);
std::string numerics_table(const std::vector<TableRun>& runs);

/// One sentence: the exact OSP verdict of the run's filters, and what it means for the paper's
/// stability guarantee ("" for controllers without the paper's filters).
std::string osp_sentence(const RunOspVerdict& v);

}  // namespace ermcsi
