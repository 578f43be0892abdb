#pragma once
// The solver the qp battery runs on: DenseQp<N, M> (test_qp), or, compiled with
// FLEET_QP_TEST_DIAGONAL (test_qp_diagonal), DiagonalQp3<M> wherever N = 3, so the same
// KKT, enumeration, degenerate, infeasible and warm-start tests run on the special case.
#include "planner/qp/dense_qp.hpp"
#include "planner/qp/diagonal_qp3.hpp"

namespace fleet::test {

template <int N, int M>
struct TestedQpOf {
    using type = fleet::planner::qp::DenseQp<N, M>;
};
#ifdef FLEET_QP_TEST_DIAGONAL
template <int M>
struct TestedQpOf<3, M> {
    using type = fleet::planner::qp::DiagonalQp3<M>;
};
#endif
template <int N, int M>
using TestedQp = typename TestedQpOf<N, M>::type;

}  // namespace fleet::test
