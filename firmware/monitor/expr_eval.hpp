#pragma once
// Postfix evaluation of one signal expression (README §1.2) at the current sample, with the
// variables bound to locations by `env` (env[d] = location of binder depth d). Fixed stack of
// kMaxExprStack values (the loader checks every expression fits). O(ops).
#include <cstdint>

#include "monitor/compiled_spec.hpp"
#include "monitor/limits.hpp"
#include "monitor/location.hpp"
#include "monitor/snapshot.hpp"

namespace fleet::monitor {

float eval_expr(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env);

/// Environments one eval_expr_batch() call evaluates. Its column stack is kMaxExprStack x
/// kExprBatch floats on the stack: 512 bytes with the firmware's 8; wide host builds (more than
/// 255 slots per binder) take 32, so a long row pays the dispatch per operation a quarter as often.
constexpr std::uint8_t kExprBatch = kMaxSlots <= 255 ? 8 : 32;

/// Columnar evaluation (README §2.2): out[j] = eval_expr(spec, e, snap, env') for j < count <=
/// kExprBatch, where env' is env with variable `var` bound to the location *vary[j]. Each
/// operation runs over the whole batch in one loop, so the interpreter's dispatch is paid once
/// per operation and batch instead of once per environment. The same float operations in the
/// same order as eval_expr: the results are bit-identical.
/// fuse: a leaf that is the right operand of the next operation is applied in the same pass
/// (one column pass fewer; the same operations per lane, so the same bits).
void eval_expr_batch(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var,
                     const Location* const* vary, std::uint8_t count, float* out, bool fuse = false);

/// eval_expr_batch with two variables varying: var_a bound to *a[j] and var_b to *b[j] in lane
/// j (count <= kExprBatch): the (centre, member) pairs of a moving domain, several centres per
/// call (README §2.8). The same float operations as eval_expr: bit-identical. dist(dist_var,
/// var_b) (either order) is taken as sqrt(dist_sq[j]): the caller's squared distances, computed
/// as Dist computes them (kNoVar: none).
void eval_expr_pairs(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var_a,
                     const Location* const* a, std::uint8_t var_b, const Location* const* b, std::uint8_t count,
                     float* out, std::uint8_t dist_var = kNoVar, const float* dist_sq = nullptr);

/// Environments one eval_expr_span() call evaluates: its runs are consecutive locations, so
/// wide builds take 128 at once (8 KB of columns on the host stack); the firmware keeps 8.
constexpr std::uint8_t kSpanBatch = kMaxSlots <= 255 ? 8 : 128;

/// eval_expr_batch with vary[j] = first + j: consecutive locations of one type (a static
/// domain's members, a row of instances), count <= kSpanBatch. Bit-identical to
/// eval_expr_batch; a leaf that is the right operand of the next operation is applied in the
/// same pass (one column pass fewer).
void eval_expr_span(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var,
                    const Location* first, std::uint8_t count, float* out);

}  // namespace fleet::monitor
