// Explicit instantiations of the header-only solver for the common sizes, so that the
// firmware library (and with it the Cortex-M4F gate) compiles every line of it; other sizes
// are instantiated where they are used.
#include "planner/qp/dense_qp.hpp"

namespace fleet::planner::qp {

template class DenseQp<3, 8>;   // UGV: CBF rows, velocity box, delta >= 0
template class DenseQp<3, 20>;  // UGV with rate box and inter-vehicle rows
template class DenseQp<4, 20>;
template class DenseQp<2, 10>;
template class DenseQp<1, 4>;

}  // namespace fleet::planner::qp
