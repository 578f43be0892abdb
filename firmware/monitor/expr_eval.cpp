#include "monitor/expr_eval.hpp"

#include <cmath>

namespace fleet::monitor {

// One flat switch per operation (no nested dispatch for the binary ones): this loop is the
// monitor's hottest code on the target (a quarter of a tick on the Cortex-M4F).
float eval_expr(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env) {
    float stack[kMaxExprStack];
    std::uint8_t top = 0;
    const ExprOp* op = spec.ops + e.begin;
    const ExprOp* const end = op + e.len;
    for (; op != end; ++op) {
        switch (op->code) {
            case ExprCode::Const: stack[top++] = op->value; break;
            case ExprCode::Attr: stack[top++] = attribute(snap.at(env[op->var]), op->attr); break;
            case ExprCode::Dist: {
                const Location& a = snap.at(env[op->var]);
                const Location& b = snap.at(env[op->var2]);
                const float dx = a.x_m - b.x_m;
                const float dy = a.y_m - b.y_m;
                stack[top++] = std::sqrt(dx * dx + dy * dy);
                break;
            }
            case ExprCode::Neg: stack[top - 1] = -stack[top - 1]; break;
            case ExprCode::Abs: stack[top - 1] = std::fabs(stack[top - 1]); break;
            case ExprCode::Add: --top; stack[top - 1] = stack[top - 1] + stack[top]; break;
            case ExprCode::Sub: --top; stack[top - 1] = stack[top - 1] - stack[top]; break;
            case ExprCode::Mul: --top; stack[top - 1] = stack[top - 1] * stack[top]; break;
            case ExprCode::Min: --top; stack[top - 1] = stack[top - 1] < stack[top] ? stack[top - 1] : stack[top]; break;
            case ExprCode::Max: --top; stack[top - 1] = stack[top - 1] > stack[top] ? stack[top - 1] : stack[top]; break;
            case ExprCode::Norm: {
                --top;
                const float a = stack[top - 1], b = stack[top];
                stack[top - 1] = std::sqrt(a * a + b * b);
                break;
            }
        }
    }
    return top > 0 ? stack[top - 1] : 0.0f;
}

namespace {

// The batch's varying locations: a pointer per environment, or a run of consecutive locations
// of one type (a static domain's or a row's members: no pointer array to build or chase).
struct PtrVary {
    const Location* const* p;
    const Location& operator[](std::uint8_t j) const { return *p[j]; }
};
struct SpanVary {
    const Location* p;
    const Location& operator[](std::uint8_t j) const { return p[j]; }
};

// Column c[j] = attribute a of location l[j]: the switch on the attribute is outside the loop.
template <typename Vary>
void gather(const Vary& l, Attr a, std::uint8_t n, float* c) {
    switch (a) {
        case Attr::X: for (std::uint8_t j = 0; j < n; ++j) c[j] = l[j].x_m; return;
        case Attr::Y: for (std::uint8_t j = 0; j < n; ++j) c[j] = l[j].y_m; return;
        case Attr::Cx:
        case Attr::Tx:
        case Attr::Sigma:
        case Attr::R: for (std::uint8_t j = 0; j < n; ++j) c[j] = l[j].a0; return;
        case Attr::Cy:
        case Attr::Ty: for (std::uint8_t j = 0; j < n; ++j) c[j] = l[j].a1; return;
    }
}

void fill(float v, std::uint8_t n, float* c) {
    for (std::uint8_t j = 0; j < n; ++j) c[j] = v;
}

bool binary(ExprCode c) {
    return c == ExprCode::Add || c == ExprCode::Sub || c == ExprCode::Mul || c == ExprCode::Min || c == ExprCode::Max ||
           c == ExprCode::Norm;
}

float Location::*member_of(Attr a) {
    switch (a) {
        case Attr::X: return &Location::x_m;
        case Attr::Y: return &Location::y_m;
        case Attr::Cy:
        case Attr::Ty: return &Location::a1;
        default: return &Location::a0;
    }
}

// x[j] = x[j] op b(j) for j < n: a binary operation whose right operand is a leaf, fused with
// the leaf (its column is never written). The same expression per lane as the two separate
// column operations.
template <typename B>
void apply(ExprCode op, float* x, std::uint8_t n, const B& b) {
    switch (op) {
        case ExprCode::Add: for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] + b(j); return;
        case ExprCode::Sub: for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] - b(j); return;
        case ExprCode::Mul: for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] * b(j); return;
        case ExprCode::Min:
            for (std::uint8_t j = 0; j < n; ++j) {
                const float a = b(j);
                x[j] = x[j] < a ? x[j] : a;
            }
            return;
        case ExprCode::Max:
            for (std::uint8_t j = 0; j < n; ++j) {
                const float a = b(j);
                x[j] = x[j] > a ? x[j] : a;
            }
            return;
        case ExprCode::Norm:
            for (std::uint8_t j = 0; j < n; ++j) {
                const float a = b(j);
                x[j] = std::sqrt(x[j] * x[j] + a * a);
            }
            return;
        default: return;
    }
}

}  // namespace

// kFullWidth: every column operation runs over the whole batch, a constant trip count the
// compiler turns into vector code; columns are then written in full (lanes past `count` hold 0
// and compute harmless values nobody reads). Otherwise over `count` lanes only.
namespace {

// Inlined into eval_expr_batch: on the firmware (one instance) a call between the two would
// cost an 8-argument call per batch.
template <bool kFullWidth, std::uint8_t kWidth, typename Vary>
[[gnu::always_inline]] inline void eval_columns(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var,
                  const Vary& vary, std::uint8_t count, float* out, bool fuse) {
    const std::uint8_t n = kFullWidth ? kWidth : count;
    float col[kMaxExprStack][kWidth];
    std::uint8_t top = 0;
    const ExprOp* op = spec.ops + e.begin;
    const ExprOp* const end = op + e.len;
    for (; op != end; ++op) {
        if (fuse && top > 0 && (op->code == ExprCode::Const || op->code == ExprCode::Attr) && op + 1 != end &&
            binary(op[1].code)) {
            // A leaf as the right operand of the next operation: one pass instead of two
            // (phi2's u.x - u.cx, phi3's dist(b, o) - o.r). Lanes past count (full width) are
            // left as they are: nobody reads them.
            float* const x = col[top - 1];
            if (op->code == ExprCode::Attr && op->var == var) {
                float Location::*const m = member_of(op->attr);
                apply(op[1].code, x, count, [&](std::uint8_t j) { return vary[j].*m; });
            } else {
                const float c = op->code == ExprCode::Const ? op->value : attribute(snap.at(env[op->var]), op->attr);
                apply(op[1].code, x, n, [c](std::uint8_t) { return c; });
            }
            ++op;
            continue;
        }
        switch (op->code) {
            case ExprCode::Const: fill(op->value, n, col[top++]); break;
            case ExprCode::Attr:
                if (op->var == var) {
                    gather(vary, op->attr, count, col[top]);
                    fill(0.0f, static_cast<std::uint8_t>(n - count), col[top] + count);
                    ++top;
                } else {
                    fill(attribute(snap.at(env[op->var]), op->attr), n, col[top++]);
                }
                break;
            case ExprCode::Dist: {
                const Location& fa = snap.at(env[op->var]);
                const Location& fb = snap.at(env[op->var2]);
                float* const c = col[top];
                // Which end varies is decided once per batch, not per lane (phi1, phi3: one end).
                if (op->var == var && op->var2 != var) {
                    for (std::uint8_t j = 0; j < count; ++j) {
                        const float dx = vary[j].x_m - fb.x_m;
                        const float dy = vary[j].y_m - fb.y_m;
                        c[j] = std::sqrt(dx * dx + dy * dy);
                    }
                } else if (op->var != var && op->var2 == var) {
                    for (std::uint8_t j = 0; j < count; ++j) {
                        const float dx = fa.x_m - vary[j].x_m;
                        const float dy = fa.y_m - vary[j].y_m;
                        c[j] = std::sqrt(dx * dx + dy * dy);
                    }
                } else {
                    for (std::uint8_t j = 0; j < count; ++j) {
                        const Location& la = op->var == var ? vary[j] : fa;
                        const Location& lb = op->var2 == var ? vary[j] : fb;
                        const float dx = la.x_m - lb.x_m;
                        const float dy = la.y_m - lb.y_m;
                        c[j] = std::sqrt(dx * dx + dy * dy);
                    }
                }
                fill(0.0f, static_cast<std::uint8_t>(n - count), col[top] + count);
                ++top;
                break;
            }
            case ExprCode::Neg: {
                float* const x = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = -x[j];
                break;
            }
            case ExprCode::Abs: {
                float* const x = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = std::fabs(x[j]);
                break;
            }
            case ExprCode::Add: {
                float* const x = col[top - 2];
                const float* const a = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] + a[j];
                --top;
                break;
            }
            case ExprCode::Sub: {
                float* const x = col[top - 2];
                const float* const a = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] - a[j];
                --top;
                break;
            }
            case ExprCode::Mul: {
                float* const x = col[top - 2];
                const float* const a = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] * a[j];
                --top;
                break;
            }
            case ExprCode::Min: {
                float* const x = col[top - 2];
                const float* const a = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] < a[j] ? x[j] : a[j];
                --top;
                break;
            }
            case ExprCode::Max: {
                float* const x = col[top - 2];
                const float* const a = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = x[j] > a[j] ? x[j] : a[j];
                --top;
                break;
            }
            case ExprCode::Norm: {
                float* const x = col[top - 2];
                const float* const a = col[top - 1];
                for (std::uint8_t j = 0; j < n; ++j) x[j] = std::sqrt(x[j] * x[j] + a[j] * a[j]);
                --top;
                break;
            }
        }
    }
    if (top == 0) {
        fill(0.0f, count, out);
        return;
    }
    const float* const r = col[top - 1];
    for (std::uint8_t j = 0; j < count; ++j) out[j] = r[j];
}

template <typename Vary>
void eval_batch(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var,
                const Vary& vary, std::uint8_t count, float* out, bool fuse) {
    // Full width only for wide builds' long batches: a domain of 3 members must not cost 32
    // lanes, and the firmware's batches of 8 are short anyway.
    if constexpr (kExprBatch > 8) {
        if (count > 8) {
            eval_columns<true, kExprBatch>(spec, e, snap, env, var, vary, count, out, fuse);
            return;
        }
    }
    eval_columns<false, kExprBatch>(spec, e, snap, env, var, vary, count, out, fuse);
}

}  // namespace

void eval_expr_batch(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var,
                     const Location* const* vary, std::uint8_t count, float* out, bool fuse) {
    eval_batch(spec, e, snap, env, var, PtrVary{vary}, count, out, fuse);
}

void eval_expr_pairs(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var_a,
                     const Location* const* a, std::uint8_t var_b, const Location* const* b, std::uint8_t count,
                     float* out, std::uint8_t dist_var, const float* dist_sq) {
    float col[kMaxExprStack][kExprBatch];
    std::uint8_t top = 0;
    // The lanes' locations of variable v: a or b, else null and the one location of env.
    const auto lanes = [&](std::uint8_t v, const Location*& fixed) -> const Location* const* {
        if (v == var_a) return a;
        if (v == var_b) return b;
        fixed = &snap.at(env[v]);
        return nullptr;
    };
    const ExprOp* op = spec.ops + e.begin;
    const ExprOp* const end = op + e.len;
    for (; op != end; ++op) {
        if (top > 0 && (op->code == ExprCode::Const || op->code == ExprCode::Attr) && op + 1 != end && binary(op[1].code)) {
            // A leaf as the right operand of the next operation, applied in the same pass.
            float* const x = col[top - 1];
            const Location* fixed = nullptr;
            const Location* const* p = op->code == ExprCode::Attr ? lanes(op->var, fixed) : nullptr;
            if (p != nullptr) {
                float Location::*const m = member_of(op->attr);
                apply(op[1].code, x, count, [&](std::uint8_t j) { return p[j]->*m; });
            } else {
                const float c = op->code == ExprCode::Const ? op->value : attribute(*fixed, op->attr);
                apply(op[1].code, x, count, [c](std::uint8_t) { return c; });
            }
            ++op;
            continue;
        }
        switch (op->code) {
            case ExprCode::Const: fill(op->value, count, col[top++]); break;
            case ExprCode::Attr: {
                const Location* fixed = nullptr;
                const Location* const* p = lanes(op->var, fixed);
                if (p != nullptr) {
                    gather(PtrVary{p}, op->attr, count, col[top]);
                } else {
                    fill(attribute(*fixed, op->attr), count, col[top]);
                }
                ++top;
                break;
            }
            case ExprCode::Dist: {
                const Location* fa = nullptr;
                const Location* fb = nullptr;
                const Location* const* pa = lanes(op->var, fa);
                const Location* const* pb = lanes(op->var2, fb);
                float* const c = col[top++];
                if ((op->var == dist_var && op->var2 == var_b) || (op->var == var_b && op->var2 == dist_var)) {
                    for (std::uint8_t j = 0; j < count; ++j) c[j] = std::sqrt(dist_sq[j]);
                    break;
                }
                // The squares gathered lane by lane, the roots then in one loop (vector roots on
                // the host: the same correctly rounded sqrt per lane).
                if (pa != nullptr && pb != nullptr) {
                    for (std::uint8_t j = 0; j < count; ++j) {
                        const float dx = pa[j]->x_m - pb[j]->x_m;
                        const float dy = pa[j]->y_m - pb[j]->y_m;
                        c[j] = dx * dx + dy * dy;
                    }
                } else {
                    for (std::uint8_t j = 0; j < count; ++j) {
                        const Location& la = pa != nullptr ? *pa[j] : *fa;
                        const Location& lb = pb != nullptr ? *pb[j] : *fb;
                        const float dx = la.x_m - lb.x_m;
                        const float dy = la.y_m - lb.y_m;
                        c[j] = dx * dx + dy * dy;
                    }
                }
                for (std::uint8_t j = 0; j < count; ++j) c[j] = std::sqrt(c[j]);
                break;
            }
            case ExprCode::Neg: {
                float* const x = col[top - 1];
                for (std::uint8_t j = 0; j < count; ++j) x[j] = -x[j];
                break;
            }
            case ExprCode::Abs: {
                float* const x = col[top - 1];
                for (std::uint8_t j = 0; j < count; ++j) x[j] = std::fabs(x[j]);
                break;
            }
            case ExprCode::Add:
            case ExprCode::Sub:
            case ExprCode::Mul:
            case ExprCode::Min:
            case ExprCode::Max:
            case ExprCode::Norm: {
                const float* const y = col[top - 1];
                apply(op->code, col[top - 2], count, [y](std::uint8_t j) { return y[j]; });
                --top;
                break;
            }
        }
    }
    if (top == 0) {
        fill(0.0f, count, out);
        return;
    }
    const float* const r = col[top - 1];
    for (std::uint8_t j = 0; j < count; ++j) out[j] = r[j];
}

// GCC turns the result column's copy into out into a memcpy, expanded on x86-64 as rep movsq
// (a tenth of phi3 at 100 agents, 8 lanes per call); a plain loop is cheaper for such runs.
// (GCC's attribute; clang, the fuzz build's compiler, has no such pass to turn off.)
#if defined(__GNUC__) && !defined(__clang__)
#define FLEET_KEEP_COPY_LOOP [[gnu::optimize("no-tree-loop-distribute-patterns")]]
#else
#define FLEET_KEEP_COPY_LOOP
#endif
FLEET_KEEP_COPY_LOOP
void eval_expr_span(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env, std::uint8_t var,
                    const Location* first, std::uint8_t count, float* out) {
    // Over `count` lanes (loops of run-time length, vectorised all the same): a run is up to
    // kSpanBatch long, and a short one must not pay for the full width.
    eval_columns<false, kSpanBatch>(spec, e, snap, env, var, SpanVary{first}, count, out, true);
}

}  // namespace fleet::monitor
