"""The call graph of a linked image (CallGraph): functions from the ELF's symbols, frames and
edges from the .ci/.su files and the disassembly, indirect calls resolved by the annotations
(site_call_names reads the statement at a call site)."""
import fnmatch
import os
import re

from elf_tools import BadInput, Toolchain, read_symbols, read_sections, section_bytes, demangle, disassemble, strip_params
from map_file import MapFile
from stack_annotations import load_annotations
from stack_inputs import find_stack_files, parse_ci, parse_su, select_linked
from stack_model import INF, INDIRECT, Func, match_any, qual_rank

class CallGraph:
    """The image's functions and call edges: symbols and disassembly of the ELF, frames and
    edges of the .ci/.su files, then the annotations applied (indirect targets, bounds)."""

    def __init__(self, args):
        self.args = args
        self.tc = Toolchain(args.tool_prefix)
        self.warnings = []
        self.issues = []     # dicts: kind, function, detail, fatal, resolved_by
        self.info = {}
        self.ann = load_annotations(args.annotations)
        if not os.path.isfile(args.elf):
            raise BadInput("ELF %s does not exist" % args.elf)
        self.elf = args.elf
        self.elf_mtime = os.path.getmtime(args.elf)
        self._load_elf()
        self._load_stack_files()
        self._load_disassembly()
        self._apply_annotations()

    # -- ELF
    multi_defined = set()

    def _load_elf(self):
        syms = read_symbols(self.tc, self.elf)
        self.symbols = syms
        self.sections = read_sections(self.tc, self.elf)
        fsyms = [s for s in syms if s.type == "FUNC" and s.defined]
        addrs = sorted({s.addr for s in fsyms})
        sizes = {}
        for s in fsyms:
            sizes[s.addr] = max(sizes.get(s.addr, 0), s.size)
        self.funcs = {}
        for i, a in enumerate(addrs):
            end = a + sizes[a] if sizes[a] else (addrs[i + 1] if i + 1 < len(addrs) else a + 2)
            self.funcs[a] = Func(a, end)
        self.addrs = addrs
        self.globals = {}
        self.locals = {}
        rank = {"GLOBAL": 0, "WEAK": 1, "LOCAL": 2}
        best = {}
        for s in fsyms:
            f = self.funcs[s.addr]
            f.names.append(s.name)
            if s.bind == "LOCAL":
                self.locals.setdefault((s.file, s.name), set()).add(s.addr)
            else:
                self.globals[s.name] = s.addr
            r = rank.get(s.bind, 3)
            if s.addr not in best or r < best[s.addr][0]:
                best[s.addr] = (r, s.name)
        dm = demangle(self.tc, sorted({s.name for s in fsyms}))
        self.demangled = dm
        for a, f in self.funcs.items():
            d = [dm.get(n, n) for n in f.names]
            f.demangled = sorted(set(d + [strip_params(x) for x in d]))
            f.display = dm.get(best[a][1], best[a][1])
        self.sym_by_name = {}
        for s in syms:
            self.sym_by_name.setdefault(s.name, s)

    def func_at(self, addr):
        """The function containing addr (thumb bit ignored), or None."""
        import bisect
        addr &= ~1
        i = bisect.bisect_right(self.addrs, addr) - 1
        if i < 0:
            return None
        f = self.funcs[self.addrs[i]]
        return f if addr < f.end else None

    def resolve_title(self, title, ctx_file):
        if title == INDIRECT:
            return None
        path, sep, name = title.rpartition(":")
        if sep and path:
            hit = self.locals.get((os.path.basename(path), name))
            if hit:
                return sorted(hit)
            title = name
        if title in self.globals:
            return [self.globals[title]]
        hit = self.locals.get((os.path.basename(ctx_file), title))
        return sorted(hit) if hit else []

    # -- .ci / .su
    def _load_stack_files(self):
        files = find_stack_files(self.args.objects)
        if self.args.map:
            self.mapf = MapFile(self.args.map)
            files = select_linked(files, self.mapf, self.warnings)
        else:
            self.mapf = None
        if not any("ci" in v or "su" in v for v in files.values()):
            raise BadInput("no .ci/.su files under %s%s (configure the build fresh: the toolchain file adds "
                           "-fstack-usage -fcallgraph-info=su)" % (", ".join(self.args.objects),
                                                                     " for the objects in the map" if self.args.map else ""))
        self.info["stack_files"] = len(files)
        ci_frames = {}
        dropped = 0
        defined_in = {}
        for stem, fl in sorted(files.items()):
            if "ci" not in fl:
                continue
            src, nodes, edges = parse_ci(fl["ci"])
            for title, node in nodes.items():
                if node is None:
                    continue
                name, loc, frame, qual = node
                ci_frames[(loc, name)] = frame
                for a in self.resolve_title(title, src):
                    f = self.funcs[a]
                    defined_in.setdefault(a, set()).add(stem)
                    if f.frame is None or frame > f.frame:
                        f.frame = frame
                    if f.qual is None or qual_rank(qual) > qual_rank(f.qual):
                        f.qual = qual
                    f.source = "ci"
            for s, t, site in edges:
                srcs = self.resolve_title(s, src)
                if t == INDIRECT:
                    for a in srcs:
                        self.funcs[a].indirect_sites.append(site or "%s (no location)" % os.path.basename(src))
                    continue
                tgts = self.resolve_title(t, src)
                if srcs and not tgts:
                    dropped += 1
                for a in srcs:
                    for b in tgts:
                        self.funcs[a].callees.setdefault(b, "ci")
        self.info["ci_edges_to_unlinked"] = dropped
        # Defined in several objects (inline/COMDAT copies, a weak definition overridden by a
        # strong one): max frame; edges only where the linked code really branches (checked
        # against the disassembly in _load_disassembly).
        self.multi_defined = {a for a, st in defined_in.items() if len(st) > 1}
        self.info["merged_definitions"] = len(self.multi_defined)
        # .su: frames for functions no .ci covered, and a cross-check of the .ci frames.
        su_only = []
        for stem, fl in sorted(files.items()):
            if "su" not in fl:
                continue
            for fname, loc, name, frame, qual in parse_su(fl["su"]):
                cf = ci_frames.get((loc, name))
                if "ci" in fl:
                    if cf is not None and cf != frame:
                        self.warnings.append("%s %s: .su says %d bytes, .ci %d" % (loc, name, frame, cf))
                    continue
                su_only.append((fname, loc, name, frame, qual))
        if su_only:
            bydm = {}
            for a, f in self.funcs.items():
                for n in f.names:
                    bydm.setdefault(self.demangled.get(n, n), set()).add(a)
            for fname, loc, name, frame, qual in su_only:
                hits = set()
                for dname, addrs in bydm.items():
                    if name == dname or name.endswith(" " + dname):
                        hits |= addrs
                for a in hits:
                    f = self.funcs[a]
                    if f.source == "ci":
                        continue
                    if f.frame is None or frame > f.frame:
                        f.frame, f.qual, f.source = frame, qual, "su"

    # -- disassembly: direct calls gcc inserted itself (libcalls), library code's frames and calls
    _BRANCH = re.compile(r"^(bl|blx|b)(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(\.[nw])?$")
    _REG = re.compile(r"^(r\d+|sl|fp|ip|lr|sb)$")

    def _load_disassembly(self):
        insns = disassemble(self.tc, self.elf)
        by_func = {}
        for ins in insns:
            f = self.func_at(ins.addr)
            if f is not None:
                by_func.setdefault(f.addr, []).append(ins)
        self.info["disasm_edges_added"] = 0
        self.info["ci_edges_not_in_code"] = 0
        for a, f in self.funcs.items():
            body = by_func.get(a, [])
            direct = set()
            frame = 0
            dynamic = False
            for ins in body:
                m = self._BRANCH.match(ins.mnem)
                if m:
                    op = ins.ops.split()[0] if ins.ops else ""
                    if self._REG.match(op):
                        if m.group(1) == "blx":
                            self._disasm_indirect(f, ins)
                        continue
                    try:
                        target = int(op, 16)
                    except ValueError:
                        continue
                    if f.addr <= target < f.end:
                        continue
                    g = self.func_at(target)
                    if g is None:
                        self.warnings.append("%s: branch at 0x%x to 0x%x outside any function" % (f.display, ins.addr, target))
                        continue
                    direct.add(g.addr)
                    if g.addr not in f.callees:
                        f.callees[g.addr] = "disasm"
                        if f.source == "ci":
                            self.info["disasm_edges_added"] += 1
                    continue
                if ins.mnem.startswith("bx") and ins.ops and ins.ops != "lr":
                    self._disasm_indirect(f, ins)
                    continue
                frame += self._sp_decrement(ins)
                if self._dynamic_sp(ins):
                    dynamic = True
            if a in self.multi_defined:
                for b in [b for b, how in f.callees.items() if how == "ci" and b not in direct]:
                    del f.callees[b]
                    self.info["ci_edges_not_in_code"] += 1
            f.disasm_frame = frame
            f.disasm_dynamic = dynamic
            if f.source is None:
                f.frame = frame
                f.qual = "dynamic" if dynamic else "static"
                f.source = "disasm"

    def _disasm_indirect(self, f, ins):
        if f.source == "ci":
            return  # the .ci lists this function's indirect calls with their source locations
        f.indirect_sites.append("0x%x: %s %s" % (ins.addr, ins.mnem, ins.ops))

    @staticmethod
    def _reglist_words(ops):
        m = re.search(r"\{([^}]*)\}", ops)
        if not m:
            return 0, 0
        words = 0
        for part in m.group(1).split(","):
            part = part.strip()
            r = re.match(r"^([sd])(\d+)-[sd](\d+)$", part)
            if r:
                n = int(r.group(3)) - int(r.group(2)) + 1
                words += n * (2 if r.group(1) == "d" else 1)
            elif re.match(r"^d\d+$", part):
                words += 2
            elif part:
                words += 1
        return words, 0

    def _sp_decrement(self, ins):
        mn = ins.mnem.split(".")[0]
        ops = ins.ops
        if mn in ("push", "vpush"):
            return 4 * self._reglist_words(ops)[0]
        if mn in ("stmdb", "stmfd", "vstmdb") and ops.startswith("sp!"):
            return 4 * self._reglist_words(ops)[0]
        if mn in ("sub", "subw") and re.match(r"^sp,\s*(sp,\s*)?#", ops):
            return int(ops.split("#")[1].split()[0], 0)
        m = re.match(r"^.*\[sp,\s*#-(\d+)\]!$", ops)
        if m and mn.startswith("str"):
            return int(m.group(1))
        return 0

    @staticmethod
    def _dynamic_sp(ins):
        mn = ins.mnem.split(".")[0]
        return mn in ("sub", "subw") and bool(re.match(r"^sp,\s*(sp,\s*)?(r\d+|ip|fp|sl)", ins.ops))

    # -- annotations
    def _targets_of(self, specs, call_names=()):
        out = set()
        empty = []
        for spec in specs:
            hit = set()
            if spec == "@none":
                continue
            if spec.startswith("@section:"):
                hit = self._section_pointers(spec[len("@section:"):])
            elif spec.startswith("@vtable:"):
                hit = self._vtable_targets(spec[len("@vtable:"):])
            elif spec.startswith("@vtable-method:"):
                hit = {a for a in self._vtable_targets(spec[len("@vtable-method:"):])
                       if any(method_name(d) in call_names for d in self.funcs[a].demangled)}
            else:
                hit = {a for a, f in self.funcs.items() if match_any(f, [spec])}
            if not hit and not spec.startswith("@section:"):
                empty.append(spec)  # an empty constructor table is normal
            out |= hit
        return out, empty

    def _section_pointers(self, name):
        if not any(s.name == name for s in self.sections):
            return set()
        return self._function_pointers_in(section_bytes(self.tc, self.elf, name))

    def _function_pointers_in(self, data):
        """Entry addresses of the functions the aligned 32-bit words of data point at."""
        out = set()
        for i in range(0, len(data) - 3, 4):
            w = int.from_bytes(data[i:i + 4], "little")
            g = self.func_at(w) if w else None
            if g is not None and g.addr == w & ~1:
                out.add(g.addr)
        return out

    def _bytes_at(self, addr, size):
        for s in self.sections:
            if "LOAD" in s.flags and s.vma <= addr and addr + size <= s.vma + s.size:
                if not hasattr(self, "_sec_cache"):
                    self._sec_cache = {}
                if s.name not in self._sec_cache:
                    self._sec_cache[s.name] = section_bytes(self.tc, self.elf, s.name)
                off = addr - s.vma
                return self._sec_cache[s.name][off:off + size]
        return b""

    def _vtable_targets(self, class_glob):
        out = set()
        for s in self.symbols:
            if s.type != "OBJECT" or not s.name.startswith("_ZTV") or not s.defined:
                continue
            d = self.demangled_object(s.name)
            cls = d[len("vtable for "):] if d.startswith("vtable for ") else d
            if not fnmatch.fnmatchcase(cls, class_glob):
                continue
            out |= self._function_pointers_in(self._bytes_at(s.value, s.size))
        return out

    def demangled_object(self, name):
        if not hasattr(self, "_obj_dm"):
            self._obj_dm = demangle(self.tc, sorted({s.name for s in self.symbols if s.name.startswith("_Z")}))
        return self._obj_dm.get(name, name)

    def _apply_annotations(self):
        self.recursion_bounds = []   # (set of addrs, depth, why, index)
        self.used = set()
        for i, e in enumerate(self.ann.get("functions", [])):
            hits = [f for f in self.funcs.values() if match_any(f, e["_patterns"])]
            if hits:
                self.used.add(("functions", i))
            k = e["_kind"]
            if k == "max_stack_bytes":
                for f in hits:
                    f.allowance = (e[k], e["why"])
            elif k == "dynamic_frame_bytes":
                for f in hits:
                    f.dyn_bound = (e[k], e["why"])
            else:
                self.recursion_bounds.append(({f.addr for f in hits}, e[k], e["why"], i))
        self.indirect_rules = []
        for i, e in enumerate(self.ann.get("indirect", [])):
            self.indirect_rules.append(e)
        stale = set()
        for f in self.funcs.values():
            for site in f.indirect_sites:
                names = site_call_names(site)
                src = site.rsplit(":", 2)[0]
                try:
                    if os.path.getmtime(src) > self.elf_mtime and src not in stale:
                        stale.add(src)
                        self.warnings.append("%s changed after the ELF was linked: call names read from it may "
                                             "not match the build (rebuild)" % src)
                except OSError:
                    pass
                targets, whys, matched = set(), [], False
                for i, e in enumerate(self.indirect_rules):
                    if "by_caller" in e or not match_any(f, e["_patterns"]):
                        continue
                    if e.get("site") and e["site"] not in site:
                        continue
                    calls = e.get("calls")
                    if calls is not None:
                        hit_names = names & set(calls)
                        if not hit_names:
                            continue
                    else:
                        hit_names = names
                    tg, empty = self._targets_of(e["targets"], hit_names)
                    self.used.add(("indirect", i))
                    if empty:
                        self.warnings.append("%s: indirect call at %s: targets %s match no linked function"
                                             % (f.display, site, empty))
                    if tg or e["targets"] == ["@none"]:
                        matched = True
                        targets |= tg
                        whys.append(e["why"])
                if matched:
                    f.resolved_indirect[site] = (targets, "; ".join(whys))
        for i, e in enumerate(self.indirect_rules):
            if "by_caller" in e:
                self._split_by_caller(i, e)

    def _split_by_caller(self, i, e):
        """Targets that depend on the caller (a function-pointer argument each caller passes as
        a constant): one copy of the function per caller, each with its own targets, so that the
        call graph holds only the paths that can happen."""
        for f in [f for f in list(self.funcs.values()) if f.addr >= 0 and match_any(f, e["_patterns"])]:
            sites = [s for s in f.indirect_sites if not e.get("site") or e["site"] in s]
            if not sites:
                continue
            self.used.add(("indirect", i))
            callers = [c for c in list(self.funcs.values()) if f.addr in c.callees]
            for c in callers:
                key = next((k for k in e["by_caller"] if match_any(c, [k])), None)
                clone = Func(-(len(self.funcs) + 1), f.end)
                clone.names, clone.demangled = f.names, f.demangled
                clone.display = "%s [called from %s]" % (f.display, strip_params(c.display))
                for attr in ("frame", "qual", "source", "allowance", "dyn_bound", "disasm_frame", "disasm_dynamic"):
                    setattr(clone, attr, getattr(f, attr))
                clone.callees = dict(f.callees)
                clone.indirect_sites = list(f.indirect_sites)
                clone.resolved_indirect = {k: v for k, v in f.resolved_indirect.items() if k not in sites}
                if key is not None:
                    tg, empty = self._targets_of(e["by_caller"][key])
                    if empty:
                        self.warnings.append("%s: targets %s match no linked function" % (clone.display, empty))
                    for site in sites:
                        clone.resolved_indirect[site] = (tg, e["why"])
                self.funcs[clone.addr] = clone
                how = c.callees.pop(f.addr)
                c.callees[clone.addr] = how
                for addrs, _n, _why, _j in self.recursion_bounds:
                    if f.addr in addrs:
                        addrs.add(clone.addr)

    # -- graph
    def edges(self, f):
        out = {}
        if f.allowance is not None:
            return out
        for b, how in f.callees.items():
            out[b] = how
        for site, (tg, _why) in f.resolved_indirect.items():
            for b in tg:
                out.setdefault(b, "indirect")
        return out

    def frame_of(self, f):
        """(bytes, issue or None)."""
        if f.allowance is not None:
            return f.allowance[0], None
        fr = f.frame if f.frame is not None else 0
        if f.qual == "dynamic":
            if f.dyn_bound is not None:
                return f.dyn_bound[0], None
            return INF, "dynamic"
        return fr, None


_SRC_CACHE = {}
_NOT_CALLS = {"if", "for", "while", "switch", "return", "sizeof", "alignof", "decltype", "static_cast",
              "reinterpret_cast", "const_cast", "noexcept", "static_assert"}


def site_call_names(site):
    """Names called in the statement at a .ci call site 'path:line:col': every identifier
    followed by '(' from that line to the end of the statement (gcc may put an inlined outer
    call's location on an inner indirect call, so the whole statement is read). Empty when the
    source cannot be read, e.g. a site found in the disassembly."""
    m = re.match(r"^(.*):(\d+):(\d+)$", site)
    if not m:
        return set()
    path, line = m.group(1), int(m.group(2))
    if path not in _SRC_CACHE:
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                _SRC_CACHE[path] = f.read().splitlines()
        except OSError:
            _SRC_CACHE[path] = None
    lines = _SRC_CACHE[path]
    if not lines or line > len(lines):
        return set()
    text = ""
    for ln in lines[line - 1:line + 5]:
        text += ln.split("//")[0] + "\n"
        if ";" in ln or "{" in ln:
            break
    return {n for n in re.findall(r"([A-Za-z_]\w*)\s*\(", text) if n not in _NOT_CALLS}


def method_name(demangled):
    """'ns::Cls::send(hal::CanFrame const&)' -> 'send'."""
    base = strip_params(demangled)
    depth, i = 0, len(base)
    while i > 0:
        c = base[i - 1]
        if c == ">":
            depth += 1
        elif c == "<":
            depth -= 1
        elif c == ":" and depth == 0:
            break
        i -= 1
    return base[i:]
