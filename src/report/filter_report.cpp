#include "ermcsi/report/filter_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ermcsi/report/json_values.h"
#include "filter_figures.h"

namespace ermcsi {
namespace {

using json = nlohmann::ordered_json;


std::string sig(double v) { return fmt_sig(v, 6); }
std::string omega(double w) { return std::isinf(w) ? "∞" : sig(w); }

std::string polynomial_text(const std::vector<double>& c) {
  // Descending powers of s, e.g. "1e+09 s + 1.1e+08".
  std::string out;
  const int n = static_cast<int>(c.size()) - 1;
  for (int i = 0; i <= n; ++i) {
    const double a = c[static_cast<size_t>(i)];
    if (a == 0.0 && n > 0) continue;
    const int power = n - i;
    std::string term = fmt_sig(std::fabs(a), 6);
    if (power > 0) term = (std::fabs(a) == 1.0 ? "" : term + " ") + (power == 1 ? "s" : fmt::format("s^{}", power));
    if (out.empty())
      out = (a < 0 ? "-" : "") + term;
    else
      out += (a < 0 ? " - " : " + ") + term;
  }
  return out.empty() ? "0" : out;
}

std::string tf_text(const TransferFunction& g) {
  return fmt::format("({}) / ({})", polynomial_text(g.num), polynomial_text(g.den));
}

std::string bands_text(const std::vector<FrequencyBand>& bands) {
  if (bands.empty()) return "none";
  std::string s;
  for (const auto& b : bands) s += (s.empty() ? "" : ", ") + fmt::format("({}, {})", omega(b.low), omega(b.high));
  return s;
}

std::string index_text(const IndexResult& r) {
  return r.boundary && r.value == 0.0 ? "0 (exactly)" : sig(r.value);
}

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_')
      s += c;
    else if (!s.empty() && s.back() != '-')
      s += '-';
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  return s.empty() ? "G" : s;
}

std::string type_title(FilterType t) {
  switch (t) {
    case FilterType::kType1: return "type 1 (eq. 21): G_P = G_F = β + α/(q+ε)";
    case FilterType::kType2: return "type 2 (eq. 22): G_P = β/(γ²q² + τγq + 1), G_F = β + α/(q+ε)";
    case FilterType::kPi: return "the MRAC/MCS 'PI' law (Remark 1): G_P = G_F = β + α/q";
  }
  return "";
}

std::string display_name(const FilterVerdict& v) { return markdown_symbols(v.filter.name); }

// ρ* as a reader should see it: −∞ is no index at all (rho_star_text's wording).
std::string rho_text(const IndexResult& r) {
  if (std::isinf(r.value) && r.value < 0) return rho_star_text(r.value);
  return index_text(r);
}

std::string claim_text(const FilterRun& run) {
  if (!run.type) return "";
  const auto& vs = run.verdicts;
  auto find = [&](const std::string& n) -> const FilterVerdict* {
    for (const auto& v : vs)
      if (v.filter.name == n) return &v;
    return nullptr;
  };
  const FilterVerdict* gp = find("G_P");
  const FilterVerdict* kf = find("G_F/(s+eps0)");
  std::string s;
  const bool paper_type = *run.type != FilterType::kPi;
  if (paper_type)
    s += "The paper (section IV-D, after eq. 22) claims: *\"Those choices satisfy the OSP condition "
         "on G_p(q) and (1/(q+ε))G_f(q).\"* The Proposition (section III-D) needs exactly these two "
         "transfer functions to be OSP.\n\n";
  else
    s += "Remark 1 of the paper claims that the 'PI' law β + α/s is **not** OSP (although SPR).\n\n";
  auto line = [&](const FilterVerdict* v, const std::string& what) {
    if (!v) return;
    s += fmt::format("- **{}**, {}: **{}** — {}.\n", display_name(*v), what,
                     v->osp ? "OSP, the claim holds" : "NOT OSP", v->reason);
  };
  line(gp, "the proportional-gain filter of eq. (18)");
  line(kf, "K_F path of eq. (19)");
  if (paper_type) {
    const bool holds = gp && kf && gp->osp && kf->osp;
    s += fmt::format("\n**Verdict on the paper's claim for {}: {}.**\n",
                     *run.type == FilterType::kType1 ? "type 1" : "type 2",
                     holds ? "it holds at these parameters"
                           : "it does NOT hold at these parameters");
    if (*run.type == FilterType::kType1)
      s += fmt::format(
          "\nIn closed form (table below) the type-1 pair is OSP exactly when ε > 0, ε₀ > 0 and "
          "βε₀ > α; ε = ε₀ is not needed. Here βε₀ = {} and α = {}. As Remark 2 says, the K_F "
          "path's condition is the stricter one (G_P needs only ε > 0). The paper writes "
          "(1/(q+ε))G_f in the claim where eq. (19) has ε₀; the check uses ε₀.\n",
          sig(run.parameters.beta * run.parameters.eps0), sig(run.parameters.alpha));
    if (*run.type == FilterType::kType2 && gp && !gp->osp)
      s += "\nType 2's G_P = β/(γ²q² + τγq + 1) has Re[1/G_P(jω)] = (1 − γ²ω²)/β, which tends to −∞: "
           "it is not OSP for any γ > 0 (its relative degree is 2). Re G_P(jω) < 0 on " +
           bands_text(gp->negative_real_bands) +
           fmt::format(
               " rad/s (1/γ = {} rad/s at this γ; the paper's Fig. 6(c) uses γ = 0.04, 1/γ = 25 "
               "rad/s). It *is* OSP on any band below 1/γ (see the band-restricted verdict when "
               "--band is given), which is the most that can be claimed for it.\n",
               sig(1.0 / run.parameters.gamma));
  } else {
    const bool holds = gp && !gp->osp;
    s += fmt::format("\n**Remark 1's claim that the PI law is not OSP: {}.**\n", holds ? "holds" : "does NOT hold");
  }
  return s;
}

// Whether the band of a band-restricted verdict covers what drives the filters in the paper's
// runs: the motion (reference-model bandwidth) and the measurement noise (its held spectrum).
std::string band_evidence_text(const FilterRun& run) {
  if (!run.band_evidence) return "";
  const BandEvidence& e = *run.band_evidence;
  std::string s = fmt::format("\n### Does the band cover what drives the filters?\n\nJudged against "
                              "{}: the filters see the output error y_E, driven by the motion the "
                              "loop follows and by the measured-velocity noise.\n\n",
                              run.band_evidence_source);
  s += markdown_table(
      {"quantity", "value", "against the band [0, " + omega(e.band_high) + "] rad/s"},
      {{"reference model (eq. 6) ω_n, ζ", fmt::format("{} rad/s, {}", sig(e.model_wn), sig(e.model_zeta)), ""},
       {"its −3 dB bandwidth", fmt::format("{} rad/s", fmt_sig(e.model_bandwidth, 4)),
        e.covers_model() ? fmt::format("covered ({}× inside)", fmt_sig(e.band_high / e.model_bandwidth, 3))
                         : "**not covered**"},
       {"noise hold time T_h", fmt::format("{} s", sig(e.noise_hold)), ""},
       {"noise half-power frequency 2.783/T_h", fmt::format("{} rad/s", fmt_sig(e.noise_half_power, 4)),
        e.band_high >= e.noise_half_power ? "inside" : "**outside**"},
       {"noise first spectral null 2π/T_h", fmt::format("{} rad/s", fmt_sig(e.noise_first_null, 4)),
        e.band_high >= e.noise_first_null ? "inside" : "**outside**"},
       {"share of the noise power in the band", fmt::format("{} %", fmt_sig(100 * e.noise_power_in_band, 3)),
        e.covers_noise() ? "covered (≥ 99 %)" : "**not covered** (< 99 %)"}});
  s += "\nThe held noise's power spectrum is ∝ sinc²(ωT_h/2) (a white sequence held for T_h); the "
       "share is (2/π)∫₀^{ω_b T_h/2} sinc² x dx.\n\n";
  if (e.covers_model() && !e.covers_noise())
    s += fmt::format(
        "**Qualified.** The band covers the motion the loop is designed to follow, but {} % of the "
        "noise power lies above {} rad/s, where the filters are driven too and where the "
        "all-frequency verdict above applies. A band-restricted OSP verdict therefore supports the "
        "Proposition for noise-free tracking only, not for the runs with measurement noise "
        "(Figs. 8, 9).\n",
        fmt_sig(100 * (1 - e.noise_power_in_band), 3), omega(e.band_high));
  else if (!e.covers_model())
    s += "**Not justified.** The band does not even cover the reference model's bandwidth.\n";
  else
    s += "**Justified.** The band covers the reference model's bandwidth and at least 99 % of the "
         "noise power.\n";
  return s;
}

}  // namespace

bool FilterRun::all_osp() const {
  return !verdicts.empty() &&
         std::all_of(verdicts.begin(), verdicts.end(), [](const FilterVerdict& v) { return v.osp; });
}

std::string render_filter_json(const FilterRun& run) {
  json j;
  j["osp"] = run.all_osp();
  j["filters"] = json::array();
  for (const auto& v : run.verdicts) {
    json f;
    f["name"] = v.filter.name;
    f["num"] = v.filter.num;
    f["den"] = v.filter.den;
    f["poles"] = json::array();
    for (const auto& p : v.poles) f["poles"].push_back({json_number(p.real()), json_number(p.imag())});
    f["stable"] = v.stable;
    f["osp"] = v.osp;
    f["boundary"] = v.stable && v.output_index.boundary;
    f["reason"] = v.reason;
    f["output_passivity_index"] = json_number(v.output_index.value);
    f["output_passivity_frequency"] = json_number(v.output_index.frequency);
    f["input_passivity_index"] = json_number(v.input_index.value);
    f["input_passivity_frequency"] = json_number(v.input_index.frequency);
    f["worst_frequency"] = json_number(v.worst_frequency());
    f["negative_real_bands"] = json::array();
    for (const auto& b : v.negative_real_bands) f["negative_real_bands"].push_back({json_number(b.low), json_number(b.high)});
    if (v.band) {
      f["band"] = {{"range", {json_number(v.band->band.low), json_number(v.band->band.high)}},
                   {"osp", v.band->osp},
                   {"output_passivity_index", json_number(v.band->output_index.value)},
                   {"output_passivity_frequency", json_number(v.band->output_index.frequency)},
                   {"input_passivity_index", json_number(v.band->input_index.value)},
                   {"input_passivity_frequency", json_number(v.band->input_index.frequency)}};
    }
    f["grid_check"] = {{"points", v.grid.points},
                       {"omega_min", json_number(v.grid.omega_min)},
                       {"omega_max", json_number(v.grid.omega_max)},
                       {"output_passivity_index", json_number(v.grid.output_index.value)},
                       {"output_passivity_frequency", json_number(v.grid.output_index.frequency)},
                       {"input_passivity_index", json_number(v.grid.input_index.value)},
                       {"input_passivity_frequency", json_number(v.grid.input_index.frequency)},
                       {"consistent", v.grid.consistent}};
    f["notes"] = v.notes;
    j["filters"].push_back(f);
  }
  if (run.type) {
    const auto& p = run.parameters;
    j["type"] = to_string(*run.type);
    j["parameters"] = {{"alpha", p.alpha}, {"beta", p.beta}, {"eps", p.eps},
                       {"eps0", p.eps0},   {"gamma", p.gamma}, {"tau", p.tau}};
  }
  if (run.closed_form) {
    json c = json::array();
    for (const auto& k : run.closed_form->conditions)
      c.push_back({{"filter", k.filter}, {"condition", k.condition}, {"evaluated", k.evaluated}, {"holds", k.holds}});
    j["closed_form"] = {
        {"conditions", c},
        {"G_P", {{"formula", run.closed_form->gp.formula}, {"index", json_number(run.closed_form->gp.index)}, {"osp", run.closed_form->gp.osp}}},
        {"G_F/(s+eps0)", {{"formula", run.closed_form->kf.formula}, {"index", json_number(run.closed_form->kf.index)}, {"osp", run.closed_form->kf.osp}}}};
  }
  return j.dump(2) + "\n";
}

std::string render_filter_text(const FilterRun& run) {
  std::string s;
  for (const auto& v : run.verdicts) s += v.FullReport();
  if (run.closed_form) {
    s += "closed-form conditions:\n";
    for (const auto& c : run.closed_form->conditions)
      s += fmt::format("  {}: {} [{}]: {}\n", c.filter, c.condition, c.evaluated, c.holds ? "holds" : "FAILS");
    s += fmt::format("  G_P: {} = {}\n", run.closed_form->gp.formula, sig(run.closed_form->gp.index));
    s += fmt::format("  G_F/(s+eps0): {} = {}\n", run.closed_form->kf.formula, sig(run.closed_form->kf.index));
  }
  s += run.all_osp() ? "result: every filter is OSP\n" : "result: NOT every filter is OSP\n";
  return s;
}

std::vector<ReportFile> render_filter_report(const FilterRun& run, const std::string& md_path) {
  namespace fs = std::filesystem;
  std::vector<ReportFile> files;
  const fs::path md(md_path);
  const fs::path fig_dir = md.parent_path() / "figures";
  const std::string stem = md.stem().string();

  std::string s = "# Adaptive gain filters: output strict passivity (OSP)\n\n";
  s += fmt::format("Regenerate with:\n\n```\n{}\n```\n\n", run.command);
  if (run.type) s += fmt::format("Filters: {}.\n\n", type_title(*run.type));
  s += claim_text(run);
  s += fmt::format("\nOverall: **{}**.\n\n", run.all_osp() ? "every filter is OSP" : "not every filter is OSP");

  if (run.type) {
    const auto& p = run.parameters;
    s += "## Parameters\n\n";
    s += markdown_table({"α", "β", "ε", "ε₀", "γ", "τ"},
                        {{sig(p.alpha), sig(p.beta),
                          *run.type == FilterType::kPi ? "0 (PI law)" : sig(p.eps), sig(p.eps0),
                          *run.type == FilterType::kType2 ? sig(p.gamma) : "(unused)",
                          *run.type == FilterType::kType2 ? sig(p.tau) : "(unused)"}});
    s += "\n";
  }

  s += "## Verdicts (exact, all frequencies ω ∈ [0, ∞])\n\n";
  s += "ρ* = inf Re[1/G(jω)] (output passivity index; OSP ⇔ stable and ρ* > 0; ρ* = 0 is the "
       "boundary and is *not* OSP), ν* = inf Re G(jω) (input passivity index).\n\n";
  std::vector<std::vector<std::string>> rows;
  for (const auto& v : run.verdicts)
    rows.push_back({display_name(v), tf_text(v.filter), v.stable ? "yes" : "no", v.osp ? "**yes**" : "**no**",
                    rho_text(v.output_index), omega(v.output_index.frequency), index_text(v.input_index),
                    omega(v.input_index.frequency), bands_text(v.negative_real_bands)});
  s += markdown_table({"filter", "G(s)", "stable", "OSP", "ρ*", "ρ* at ω (rad/s)", "ν*", "ν* at ω (rad/s)",
                       "Re G < 0 on ω (rad/s)"},
                      rows);
  s += "\nReasons:\n\n";
  for (const auto& v : run.verdicts) s += fmt::format("- {}: {}.\n", display_name(v), v.reason);

  if (run.closed_form) {
    s += "\n## Exact conditions (closed form, derived in `include/ermcsi/verify/osp_conditions.h`)\n\n";
    std::vector<std::vector<std::string>> c;
    for (const auto& k : run.closed_form->conditions)
      c.push_back({markdown_symbols(k.filter), markdown_symbols(k.condition), markdown_symbols(k.evaluated), k.holds ? "holds" : "**fails**"});
    s += markdown_table({"filter", "condition", "at these parameters", ""}, c);
    s += "\n";
    std::vector<std::vector<std::string>> f;
    for (const ClosedFormFilter* cf : {&run.closed_form->gp, &run.closed_form->kf}) {
      const FilterVerdict* v = nullptr;
      for (const auto& x : run.verdicts)
        if (x.filter.name == cf->name) v = &x;
      if (!v) continue;
      const bool agree = cf->osp == v->osp;
      f.push_back({markdown_symbols(cf->name), markdown_symbols(cf->formula), rho_text({cf->index, 0.0, false}),
                   rho_text(v->output_index),
                   agree ? "yes" : "**NO**"});
    }
    s += markdown_table({"filter", "closed form", "ρ* (formula)", "ρ* (exact numeric)", "verdicts agree"}, f);
  }

  s += "\n## Failing bands\n\n";
  bool any = false;
  for (const auto& v : run.verdicts) {
    if (v.negative_real_bands.empty()) continue;
    any = true;
    s += fmt::format("- {}: Re G(jω) < 0 (so Re[1/G] < 0 too) for ω ∈ {} rad/s.\n", display_name(v),
                     bands_text(v.negative_real_bands));
  }
  if (!any) s += "No filter has a frequency with Re G(jω) < 0.\n";
  for (const auto& v : run.verdicts)
    if (!v.osp && v.negative_real_bands.empty())
      s += fmt::format("- {} is not OSP without a negative-real band: {}.\n", display_name(v), v.reason);

  bool banded = false;
  for (const auto& v : run.verdicts)
    if (v.band) banded = true;
  if (banded) {
    s += "\n## Band-restricted verdicts (beside, not instead of, the verdicts above)\n\n";
    std::vector<std::vector<std::string>> b;
    for (const auto& v : run.verdicts)
      if (v.band)
        b.push_back({display_name(v), fmt::format("[{}, {}]", omega(v.band->band.low), omega(v.band->band.high)),
                     v.band->osp ? "yes" : "no", index_text(v.band->output_index),
                     omega(v.band->output_index.frequency), index_text(v.band->input_index)});
    s += markdown_table({"filter", "band (rad/s)", "OSP in band", "ρ*_band", "at ω (rad/s)", "ν*_band"}, b);
    s += band_evidence_text(run);
  }

  s += "\n## Cross-check on a dense logarithmic grid\n\n";
  s += "The grid evaluates G(jω) directly (no polynomials); its minima are upper bounds of the exact "
       "infima and must never fall below them.\n\n";
  std::vector<std::vector<std::string>> g;
  for (const auto& v : run.verdicts)
    g.push_back({display_name(v), std::to_string(v.grid.points),
                 fmt::format("[{}, {}]", sig(v.grid.omega_min), sig(v.grid.omega_max)),
                 sig(v.grid.output_index.value), omega(v.grid.output_index.frequency), rho_text(v.output_index),
                 sig(v.grid.input_index.value), index_text(v.input_index),
                 v.grid.consistent ? "yes" : "**NO**"});
  s += markdown_table({"filter", "points", "ω range (rad/s)", "grid min Re[1/G]", "at ω", "exact ρ*",
                       "grid min Re G", "exact ν*", "consistent"},
                      g);

  s += "\n## Method\n\n"
       "Re[D(jω)N(−jω)], |N(jω)|² and |D(jω)|² are polynomials in x = ω², so Re[1/G] and Re G are "
       "rational functions of x. Factors of G at s = 0 and on the imaginary axis are cancelled "
       "exactly (limits), the infimum is taken over x = 0, the real non-negative roots of the "
       "derivative's numerator (balanced companion-matrix eigenvalues, polished by safeguarded "
       "Newton, plus a sign-change scan), and the limit ω → ∞; the bands come from the real "
       "non-negative roots of the numerator. Values below 1e-12 of their terms' magnitude count "
       "as exactly 0.\n";

  s += "\n## Figures\n\n";
  if (!run.verdicts.empty()) {
    const fs::path bode = fig_dir / (stem + "-bode.svg");
    double band_high = 0.0;
    for (const auto& v : run.verdicts)
      if (v.band) band_high = v.band->band.high;
    files.push_back({bode.string(), filter_bode_svg(run.verdicts, band_high)});
    std::string names;
    for (const auto& v : run.verdicts) names += (names.empty() ? "" : " and ") + display_name(v);
    s += fmt::format("### Bode plot\n\n![Bode plot of {}]({})\n\nShaded: the frequencies where Re "
                     "G(jω) < 0, i.e. the phase leaves [−90°, 90°] and the filter is not even "
                     "passive there.\n\n",
                     names, relative_link(md_path, bode.string()));
  }
  for (const auto& v : run.verdicts) {
    const std::string base = stem + "-" + slug(v.filter.name);
    const fs::path nyq = fig_dir / (base + "-nyquist.svg");
    const fs::path inv = fig_dir / (base + "-re-inv.svg");
    files.push_back({nyq.string(), filter_nyquist_svg(v)});
    files.push_back({inv.string(), filter_inverse_real_svg(v)});
    s += fmt::format("### {}\n\n![Nyquist plot of {}]({})\n\n![Re[1/G(jω)] of {}]({})\n\n", display_name(v),
                     display_name(v), relative_link(md_path, nyq.string()), display_name(v),
                     relative_link(md_path, inv.string()));
  }
  bool notes = false;
  for (const auto& v : run.verdicts)
    if (!v.notes.empty()) notes = true;
  if (notes) {
    s += "## Notes\n\n";
    for (const auto& v : run.verdicts)
      for (const auto& n : v.notes) s += fmt::format("- {}: {}\n", display_name(v), n);
  }
  s += provenance_footer(run.command);
  files.push_back({md_path, s});
  return files;
}

}  // namespace ermcsi
