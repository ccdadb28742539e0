// The figures of the filter report (report stage, private): Nyquist plots with frequency
// markers, Re[1/G(jω)] over log ω, and the Bode plot of the filter pair with the bands where
// Re G(jω) < 0 shaded. They draw FilterVerdict's own grid samples; nothing here decides a
// passivity property.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/verify/passivity.h"

namespace ermcsi {

/// Nyquist plot of v's grid (ω > 0 and its mirror) with decade frequency markers and the OSP disk
/// when ρ* is finite and nonzero; when |G| spans more than two decades a log-magnitude view
/// (radius log10(|G|/g0), same phase) is stacked below, so that small and large |G| are both seen.
std::string filter_nyquist_svg(const FilterVerdict& v);

/// Re[1/G(jω)] over log ω with the exact ρ* and the zero crossings.
std::string filter_inverse_real_svg(const FilterVerdict& v);

/// Bode magnitude and phase of every verdict's filter on one log-ω axis, the frequencies where
/// Re G(jω) < 0 (phase beyond ±90°) shaded per filter, `band_high` (> 0) marked when finite.
std::string filter_bode_svg(const std::vector<FilterVerdict>& verdicts, double band_high);

}  // namespace ermcsi
