// The --json summary and terminal text of a campaign.
#include "ermcsi/report/campaign_report.h"

#include <fmt/format.h>

#include "ermcsi/report/json_values.h"

namespace ermcsi {

namespace {

using nlohmann::json;

json interval_json(const Interval& i) {
  return {{"value", json_number(i.value)}, {"lower", json_number(i.lower)},
          {"upper", json_number(i.upper)}};
}

json values_json(const SampleValues& v) {
  json j = json::object();
  for (const auto& [name, x] : v.named()) j[name] = json_number(x);
  if (v.noise_seed) j["noise_seed"] = *v.noise_seed;
  return j;
}

json metric_json(const MetricResult& m, const CampaignResult& r, long k) {
  const DistributionSummary& s = m.summary;
  json j = {{"unit", sample_metric_units()[sample_metric_index(m.metric)]}, {"n", s.n}};
  if (s.n == 0) return j;
  j["mean"] = interval_json(s.mean);
  j["sd"] = json_number(s.sd);
  j["min"] = json_number(s.min);
  j["max"] = json_number(s.max);
  j["q05"] = interval_json(s.q05);
  j["q50"] = interval_json(s.q50);
  j["q95"] = interval_json(s.q95);
  const size_t kk = r.controllers.size();
  for (size_t i = 0; i < r.records.size(); i += kk)
    if (r.records[i].sample == m.worst_sample)
      j["worst"] = {{"sample", m.worst_sample}, {"value", json_number(m.worst_value)},
                    {"values", values_json(r.records[i + k].values)}};
  return j;
}

json controller_json(const CampaignSpec& spec, const CampaignResult& r, size_t k) {
  const ControllerResult& c = r.controllers[k];
  json j = {{"name", c.name},
            {"kind", to_string(spec.controllers[k].nominal.controller.kind)},
            {"completed", c.completed},
            {"diverged", c.diverged},
            {"too_slow", c.too_slow},
            {"failure_probability", interval_json(c.failure_probability)}};
  json metrics = json::object();
  for (const MetricResult& m : c.metrics) metrics[m.metric] = metric_json(m, r, static_cast<long>(k));
  j["metrics"] = std::move(metrics);
  json req = json::array();
  for (const RequirementResult& q : c.requirements)
    req.push_back({{"metric", q.requirement.metric},
                   {"threshold", json_number(q.requirement.threshold)},
                   {"violations", q.violations},
                   {"n", q.n},
                   {"probability", interval_json(q.probability)}});
  j["requirements"] = std::move(req);
  return j;
}

}  // namespace

json campaign_json(const CampaignSpec& spec, const CampaignResult& r) {
  const ClosedLoopSpec& nominal = spec.controllers.at(0).nominal;
  json u = json::array();
  for (const Uncertainty& x : spec.uncertainties) u.push_back(x.describe());
  json j;
  j["campaign"] = {{"samples", r.samples},        {"finished", r.finished},
                   {"partial", r.partial},        {"stop_reason", r.stop_reason},
                   {"sampling", to_string(spec.sampling)}, {"seed", spec.seed},
                   {"robot", nominal.robot.name()}, {"scenario", nominal.scenario.name},
                   {"duration", json_number(nominal.scenario.duration)},
                   {"uncertainties", std::move(u)}};
  json cs = json::array();
  for (size_t k = 0; k < r.controllers.size(); ++k) cs.push_back(controller_json(spec, r, k));
  j["controllers"] = std::move(cs);
  json d = json::array();
  for (const PairedDifference& p : r.differences) {
    json x = {{"controller", p.controller}, {"baseline", p.baseline}, {"metric", p.metric},
              {"n", p.n}};
    if (p.n > 0) {
      x["mean_difference"] = interval_json(p.mean_difference);
      x["median_difference"] = interval_json(p.median_difference);
      x["probability_better"] = interval_json(p.probability_better);
    }
    d.push_back(std::move(x));
  }
  j["differences"] = std::move(d);
  return j;
}

std::string campaign_text(const CampaignSpec& spec, const CampaignResult& r) {
  const ClosedLoopSpec& nominal = spec.controllers.at(0).nominal;
  std::string out = fmt::format("campaign: {} on {}, {} of {} samples ({}, seed {}){}\n",
                                nominal.scenario.name, nominal.robot.name(), r.finished, r.samples,
                                to_string(spec.sampling), spec.seed,
                                r.partial ? " — partial: " + r.stop_reason : "");
  for (const Uncertainty& u : spec.uncertainties) out += "  " + u.describe() + "\n";
  for (const ControllerResult& c : r.controllers) {
    out += fmt::format("{}: {} completed, {} diverged, {} too slow\n", c.name, c.completed,
                       c.diverged, c.too_slow);
    for (const MetricResult& m : c.metrics) {
      const DistributionSummary& s = m.summary;
      if (s.n == 0) continue;
      out += fmt::format("  {:<22} mean {:<11.4g} sd {:<11.4g} q05 {:<11.4g} q50 {:<11.4g} q95 "
                         "{:.4g} [{:.4g}, {:.4g}]  worst #{}\n",
                         m.metric, s.mean.value, s.sd, s.q05.value, s.q50.value, s.q95.value,
                         s.q95.lower, s.q95.upper, m.worst_sample);
    }
    for (const RequirementResult& q : c.requirements)
      out += fmt::format("  P({} > {:g}) = {:.3g} [{:.3g}, {:.3g}] ({} of {})\n", q.requirement.metric,
                         q.requirement.threshold, q.probability.value, q.probability.lower,
                         q.probability.upper, q.violations, q.n);
  }
  for (const PairedDifference& p : r.differences)
    if (p.n > 0)
      out += fmt::format("{} - {}: {:<22} mean {:.4g} [{:.4g}, {:.4g}]  P(better) {:.3g} ({} pairs)\n",
                         p.controller, p.baseline, p.metric, p.mean_difference.value,
                         p.mean_difference.lower, p.mean_difference.upper,
                         p.probability_better.value, p.n);
  return out;
}

}  // namespace ermcsi
