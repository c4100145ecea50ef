// Human-readable summaries of domains and cases (what `anxfsi info` and
// `anxfsi run --dry-run` print).
#pragma once

#include "anxfsi/config/case_config.h"
#include "anxfsi/core/mesh_io.h"
#include "anxfsi/core/mesh_measures.h"
#include <ostream>

namespace anxfsi::app
{
/// Counts, DOFs per space, tagged measures (mm^3, mm^2) and quality of one
/// mesh ("fluid" or "solid"); the fluid's velocity or the solid's
/// displacement is of `degree` (1 or 2). Collective; prints on rank 0.
void print_mesh_summary(std::ostream& out, const std::string& part,
                        const TaggedMesh& mesh, int degree = 1);

/// Summary of every part of a domain. Collective; prints on rank 0.
void print_domain_summary(std::ostream& out, const Domain& domain,
                          int displacement_degree = 1, int velocity_degree = 1);

/// The physics blocks a case builds and the solvers it would run.
void print_case_plan(std::ostream& out, const config::Case& c);
} // namespace anxfsi::app
