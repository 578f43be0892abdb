"""The stack analysis' model: a function (frame, callees, indirect sites, bounds), its name
patterns, the exception-frame sizes of ARMv7-M."""
import fnmatch
import math
import re

INF = math.inf
INDIRECT = "__indirect_call"
ANNOTATION_FORMAT = "fleet-stack-annotations/1"

# ARMv7-M ARM B1.5.6/B1.5.7: the basic exception frame is 8 words; with an active FP context
# (CONTROL.FPCA, set by the first FP instruction in thread mode) 26 words (S0-S15, FPSCR and a
# reserved word on top). CCR.STKALIGN (reset value 1 on the Cortex-M4) may add one padding word
# to realign SP to 8 bytes.
EXC_FRAME_BASIC = 8 * 4
EXC_FRAME_FP = 26 * 4
EXC_ALIGN_PAD = 4


class Func:
    def __init__(self, addr, end):
        self.addr = addr
        self.end = end
        self.names = []          # symbol names at this address (aliases included)
        self.display = None      # demangled preferred name
        self.demangled = []      # demangled forms of names, with and without parameter lists
        self.frame = None        # bytes
        self.qual = None         # static | dynamic | dynamic,bounded
        self.source = None       # ci | su | disasm
        self.callees = {}        # addr -> how the edge is known (ci | disasm | annotation)
        self.indirect_sites = []  # call-site labels of indirect calls
        self.resolved_indirect = {}  # site -> (targets, why)
        self.allowance = None    # (bytes, why): total stack incl. callees, from annotations
        self.dyn_bound = None    # (bytes, why)
        self.disasm_frame = None
        self.disasm_dynamic = False
        self.notes = []

    def patterns(self):
        # Also the name without GCC's clone suffixes (".constprop.0", " [clone .isra.0]", ...)
        # and without its parameter list, so an annotation names the source function.
        out = self.names + self.demangled
        for n in list(out):
            base = re.sub(r"( \[clone [^\]]*\])+$", "", n)
            base = re.sub(r"(\.(constprop|isra|part|cold|lto_priv)\.\d+)+$", "", base)
            out.append(base)
            if "(" in base:
                out.append(base[:base.index("(")])
        return out


def qual_rank(q):
    return {"static": 0, "dynamic,bounded": 1, "dynamic": 2}.get(q, 2)


def match_any(func, patterns):
    for p in patterns:
        for n in func.patterns():
            if fnmatch.fnmatchcase(n, p):
                return True
    return False
