"""The annotation file (annotations.json, format in README.md): indirect-call targets, recursion
bounds, dynamic-frame bounds, library allowances."""
import json

from elf_tools import BadInput
from stack_model import ANNOTATION_FORMAT

def load_annotations(path):
    if not path:
        return {"format": ANNOTATION_FORMAT}
    try:
        with open(path, encoding="utf-8") as f:
            ann = json.load(f)
    except (OSError, ValueError) as e:
        raise BadInput("annotation file %s: %s" % (path, e))
    if ann.get("format") != ANNOTATION_FORMAT:
        raise BadInput("annotation file %s: \"format\" must be \"%s\"" % (path, ANNOTATION_FORMAT))
    for key in ("functions", "indirect"):
        for i, e in enumerate(ann.get(key, [])):
            if not isinstance(e, dict) or not e.get("why"):
                raise BadInput("annotation file %s: %s[%d] has no \"why\" (every bound must say where it comes from)"
                               % (path, key, i))
            pats = e.get("match") if key == "functions" else e.get("caller")
            if isinstance(pats, str):
                pats = [pats]
            if not pats or not all(isinstance(p, str) for p in pats):
                raise BadInput("annotation file %s: %s[%d] needs \"%s\" (a pattern or a list)"
                               % (path, key, i, "match" if key == "functions" else "caller"))
            e["_patterns"] = pats
            if key == "functions":
                kinds = [k for k in ("max_stack_bytes", "recursion_depth", "dynamic_frame_bytes") if k in e]
                if len(kinds) != 1 or not isinstance(e[kinds[0]], int) or e[kinds[0]] < 0:
                    raise BadInput("annotation file %s: functions[%d] needs exactly one non-negative integer of "
                                   "max_stack_bytes, recursion_depth, dynamic_frame_bytes" % (path, i))
                e["_kind"] = kinds[0]
            else:
                bc = e.get("by_caller")
                if bc is not None:
                    if (not isinstance(bc, dict) or not bc or "targets" in e or
                            not all(isinstance(v, list) and v for v in bc.values())):
                        raise BadInput("annotation file %s: indirect[%d]: by_caller maps caller patterns to "
                                       "non-empty target lists (and replaces \"targets\")" % (path, i))
                    continue
                t = e.get("targets")
                if not isinstance(t, list) or not t or not all(isinstance(x, str) for x in t):
                    raise BadInput("annotation file %s: indirect[%d] needs a non-empty \"targets\" list" % (path, i))
    pr = ann.get("isr_priorities", {})
    if not isinstance(pr, dict) or not all(isinstance(v, int) for v in pr.values()):
        raise BadInput("annotation file %s: isr_priorities must map handler patterns to integers" % path)
    n = ann.get("isr_nesting", 1)
    if not isinstance(n, int) or n < 1:
        raise BadInput("annotation file %s: isr_nesting must be an integer >= 1" % path)
    return ann
