#include "monitor/expr_eval.hpp"

#include <cmath>

namespace fleet::monitor {

float eval_expr(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env) {
    float stack[kMaxExprStack];
    std::uint8_t top = 0;
    for (std::uint16_t i = 0; i < e.len; ++i) {
        const ExprOp& op = spec.ops[e.begin + i];
        switch (op.code) {
            case ExprCode::Const: stack[top++] = op.value; break;
            case ExprCode::Attr: stack[top++] = attribute(snap.at(env[op.var]), op.attr); break;
            case ExprCode::Dist: {
                const Location& a = snap.at(env[op.var]);
                const Location& b = snap.at(env[op.var2]);
                const float dx = a.x_m - b.x_m;
                const float dy = a.y_m - b.y_m;
                stack[top++] = std::sqrt(dx * dx + dy * dy);
                break;
            }
            case ExprCode::Neg: stack[top - 1] = -stack[top - 1]; break;
            case ExprCode::Abs: stack[top - 1] = std::fabs(stack[top - 1]); break;
            default: {
                const float b = stack[--top];
                const float a = stack[top - 1];
                float r = 0.0f;
                switch (op.code) {
                    case ExprCode::Add: r = a + b; break;
                    case ExprCode::Sub: r = a - b; break;
                    case ExprCode::Mul: r = a * b; break;
                    case ExprCode::Min: r = a < b ? a : b; break;
                    case ExprCode::Max: r = a > b ? a : b; break;
                    case ExprCode::Norm: r = std::sqrt(a * a + b * b); break;
                    default: break;
                }
                stack[top - 1] = r;
                break;
            }
        }
    }
    return top > 0 ? stack[top - 1] : 0.0f;
}

}  // namespace fleet::monitor
