#pragma once
// The solver the qp battery runs on: DenseQp<N, M>, and wherever N = 3 either DenseQp<3, M> or
// DiagonalQp3<M>, chosen when the binary starts by FLEET_QP_TESTED (CTest's test_qp_diagonal runs
// test_qp with FLEET_QP_TESTED=diagonal), so the same KKT, enumeration, degenerate, infeasible
// and warm-start tests run on the special case. One binary for both: the battery, the slowest
// sources of host-debug, compiles once.
#include "planner/qp/dense_qp.hpp"
#include "planner/qp/diagonal_qp3.hpp"

namespace fleet::test {

/// True when FLEET_QP_TESTED is "diagonal" (read once; anything else but unset or "dense" aborts
/// the run, so a misspelt value cannot quietly test the other solver).
bool tested_qp_is_diagonal();

/// N = 3: one of the two solvers, the same for every instance in the run.
template <int M>
class EitherQp3 {
public:
    fleet::planner::qp::QpStatus solve(const fleet::planner::qp::QpProblem<3, M>& p,
                                       fleet::planner::qp::QpSolution<3, M>& out, bool warm_start = true) {
        return diagonal_ ? diagonal_qp_.solve(p, out, warm_start) : dense_qp_.solve(p, out, warm_start);
    }
    void reset() {
        dense_qp_.reset();
        diagonal_qp_.reset();
    }
    /// The last solve ran the special case itself (not its fallback, not DenseQp).
    bool last_solved_diagonally() const {
        return diagonal_ && diagonal_qp_.last_path() == fleet::planner::qp::QpPath::Diagonal;
    }

private:
    bool diagonal_ = tested_qp_is_diagonal();
    fleet::planner::qp::DenseQp<3, M> dense_qp_;
    fleet::planner::qp::DiagonalQp3<M> diagonal_qp_;
};

template <int N, int M>
struct TestedQpOf {
    using type = fleet::planner::qp::DenseQp<N, M>;
};
template <int M>
struct TestedQpOf<3, M> {
    using type = EitherQp3<M>;
};
template <int N, int M>
using TestedQp = typename TestedQpOf<N, M>::type;

}  // namespace fleet::test
