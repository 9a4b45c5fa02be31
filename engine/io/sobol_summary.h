#pragma once
// /summary/sobol: the Sobol indices of a sobol sweep's rows (a Saltelli design,
// design.kind == saltelli; sampling/saltelli_design.h) by io/sobol_indices.h.
//
// The rows are read a block at a time and bucketed by their plan index (/samples/index, so a
// shard's scattered rows land in their groups): plan index i is group i / (P + 2), role
// i % (P + 2) (0: A, 1: B, 2 + j: AB^(j)); rows beyond the last complete group of N (P + 2)
// are ignored. Per quantity (design.quantities: F_max_N, F_max_eigen_N, F_adm_passive_N, the
// evaluated ones), a group counts only if all its P + 2 rows are completed with status ok and
// a finite value of that quantity: groups_used. A group whose P + 2 rows are all completed but
// that does not count (a failed sample, a non-finite value) is dropped: groups_dropped. Groups
// with a row not completed yet (a running study, a shard alone) are in neither count. The
// estimators and the bootstrap run over the used groups in group order, with design.bootstrap
// resamples and the study seed. Memory: one double per plan row and quantity.

#include "engine/io/design_layout.h"
#include "engine/io/results_records.h"
#include "engine/io/row_source.h"

namespace buckle::io {

// design.kind must be saltelli (throws std::invalid_argument otherwise, or for a quantity that
// is not one of the three).
SobolData sobol_summary(const RowSource& rows, const DesignLayout& design);

}  // namespace buckle::io
