// The statistics of a campaign's finished samples: per controller the outcomes, each metric's
// distribution with bootstrap intervals and its worst sample, requirement-violation
// probabilities (Wilson), and every controller's paired difference from the first.
#include <algorithm>

#include "ermcsi/campaign/campaign.h"

namespace ermcsi {

namespace {

// A bootstrap stream per (controller, metric, purpose), so no statistic depends on another's.
BootstrapOptions stream(const BootstrapOptions& b, long controller, long metric, long purpose) {
  BootstrapOptions o = b;
  o.seed = splitmix64(splitmix64(splitmix64(b.seed) + controller) + metric) + purpose;
  return o;
}

std::vector<const SampleRecord*> of_controller(const CampaignResult& r, int k) {
  std::vector<const SampleRecord*> out;
  for (const SampleRecord& s : r.records)
    if (s.controller == k) out.push_back(&s);
  return out;
}

MetricResult metric_result(const std::vector<const SampleRecord*>& recs, int i,
                           const BootstrapOptions& b) {
  MetricResult m;
  m.metric = sample_metric_names()[i];
  std::vector<double> x;
  for (const SampleRecord* r : recs) {
    if (r->termination != Termination::kCompleted) continue;
    const double v = r->metrics[i];
    if (m.worst_sample < 0 || v > m.worst_value) {
      m.worst_sample = r->sample;
      m.worst_value = v;
    }
    x.push_back(v);
  }
  if (!x.empty()) m.summary = summarize(x, b);
  return m;
}

ControllerResult controller_result(const CampaignSpec& spec, const CampaignResult& r, int k,
                                   const BootstrapOptions& b) {
  ControllerResult c;
  c.name = spec.controllers[k].name;
  const auto recs = of_controller(r, k);
  for (const SampleRecord* s : recs) {
    if (s->termination == Termination::kCompleted) ++c.completed;
    else if (s->termination == Termination::kDiverged) ++c.diverged;
    else ++c.too_slow;
  }
  const long n = static_cast<long>(recs.size());
  if (n > 0) c.failure_probability = wilson_interval(n - c.completed, n);
  const ClosedLoopSpec& loop = spec.controllers[k].nominal;
  for (int i = 0; i < static_cast<int>(sample_metric_names().size()); ++i)
    if (sample_metric_applies(i, loop)) c.metrics.push_back(metric_result(recs, i, stream(b, k, i, 0)));
  for (const MetricThreshold& q : spec.requirements) {
    RequirementResult rr;
    rr.requirement = q;
    rr.n = n;
    const int i = sample_metric_index(q.metric);
    for (const SampleRecord* s : recs)
      if (s->termination != Termination::kCompleted || s->metrics[i] > q.threshold) ++rr.violations;
    if (n > 0) rr.probability = wilson_interval(rr.violations, n);
    c.requirements.push_back(rr);
  }
  return c;
}

PairedDifference paired(const CampaignSpec& spec, const CampaignResult& r, int k, int i,
                        const BootstrapOptions& b) {
  PairedDifference d;
  d.controller = spec.controllers[k].name;
  d.baseline = spec.controllers[0].name;
  d.metric = sample_metric_names()[i];
  const long kk = static_cast<long>(spec.controllers.size());
  std::vector<double> diff;
  long better = 0;
  for (size_t s = 0; s + kk <= r.records.size(); s += kk) {  // records are sample-major
    const SampleRecord &base = r.records[s], &other = r.records[s + k];
    if (base.termination != Termination::kCompleted || other.termination != Termination::kCompleted)
      continue;
    diff.push_back(other.metrics[i] - base.metrics[i]);
    if (diff.back() < 0) ++better;
  }
  d.n = static_cast<long>(diff.size());
  if (diff.empty()) return d;
  const DistributionSummary s = summarize(diff, b);
  d.mean_difference = s.mean;
  d.median_difference = s.q50;
  d.probability_better = wilson_interval(better, d.n);
  return d;
}

}  // namespace

void compute_statistics(const CampaignSpec& spec, const BootstrapOptions& b, CampaignResult* r) {
  r->controllers.clear();
  r->differences.clear();
  const int k = static_cast<int>(spec.controllers.size());
  for (int c = 0; c < k; ++c) r->controllers.push_back(controller_result(spec, *r, c, b));
  const ClosedLoopSpec& base = spec.controllers[0].nominal;
  for (int c = 1; c < k; ++c)
    for (int i = 0; i < static_cast<int>(sample_metric_names().size()); ++i)
      if (sample_metric_applies(i, base) &&
          sample_metric_applies(i, spec.controllers[c].nominal))
        r->differences.push_back(paired(spec, *r, c, i, stream(b, c, i, 1)));
}

}  // namespace ermcsi
