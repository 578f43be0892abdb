// Explicit instantiations of the header-only diagonal special case for the UGV sizes, so
// that the firmware library (and with it the Cortex-M4F gate) compiles every line of it.
#include "planner/qp/diagonal_qp3.hpp"

namespace fleet::planner::qp {

template class DiagonalQp3<8>;   // CBF rows, velocity box, delta >= 0
template class DiagonalQp3<16>;  // the same with 8 inter-vehicle rows
template class DiagonalQp3<12>;  // the planner's rows (kQpRows), its boxes as bounds

}  // namespace fleet::planner::qp
