#pragma once
// Postfix evaluation of one signal expression (README §1.2) at the current sample, with the
// variables bound to locations by `env` (env[d] = location of binder depth d). Fixed stack of
// kMaxExprStack values (the loader checks every expression fits). O(ops).
#include "monitor/compiled_spec.hpp"
#include "monitor/location.hpp"
#include "monitor/snapshot.hpp"

namespace fleet::monitor {

float eval_expr(const CompiledSpec& spec, ExprRef e, const Snapshot& snap, const LocRef* env);

}  // namespace fleet::monitor
