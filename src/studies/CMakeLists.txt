# The paper reproduction: the runs behind Figs. 5–9 and one verdict per claim of section IV-E.
ermcsi_stage(studies
  SOURCES
    mrac_verdict.cpp
    paper_claims.cpp
    paper_reproduction.cpp
  DEPS ermcsi_tune fmt::fmt)
