"""Worst-case stack depth over the call graph (Analysis): per root the deepest chain, cycles
through their annotated recursion bound (strongly connected components, Tarjan), and the
issues that make a depth unbounded."""
from call_graph import CallGraph
from stack_model import INF


class Analysis(CallGraph):
    def analyse(self, roots):
        # Reachable set from all roots.
        seen = set()
        stack = [r for r in roots]
        while stack:
            a = stack.pop()
            if a in seen:
                continue
            seen.add(a)
            stack.extend(self.edges(self.funcs[a]).keys())
        self.reachable = seen
        sccs = tarjan(seen, lambda a: self.edges(self.funcs[a]).keys())
        depth = {}
        nxt = {}     # addr -> next addr in the deepest chain, or ("scc", id)
        self.scc_info = {}
        for comp in sccs:   # reverse topological order: callees first
            cyclic = len(comp) > 1 or comp[0] in self.edges(self.funcs[comp[0]])
            if not cyclic:
                a = comp[0]
                self._single(a, depth, nxt)
            else:
                self._cycle(comp, depth, nxt)
        self.depth = depth
        self.nxt = nxt
        # Issues (reachable only).
        for a in sorted(seen):
            f = self.funcs[a]
            if f.allowance is not None:
                if f.source == "ci":
                    self.warnings.append("%s: max_stack_bytes annotation overrides its .ci information" % f.display)
                continue
            if f.qual == "dynamic":
                self._issue("dynamic", f, "dynamic stack frame (alloca/VLA)", f.dyn_bound)
            elif f.qual == "dynamic,bounded":
                self._issue("dynamic_bounded", f, "gcc bounds the dynamic frame at %d bytes" % (f.frame or 0), ("gcc", ""), fatal=False)
            for site in f.indirect_sites:
                r = f.resolved_indirect.get(site)
                if r:
                    names = sorted(self.funcs[b].display for b in r[0])
                    self._issue("indirect", f, "indirect call at %s -> %d target(s): %s" % (site, len(names), ", ".join(names[:8]) + (" ..." if len(names) > 8 else "")), (None, r[1]))
                else:
                    self._issue("indirect", f, "indirect call at %s with no annotated targets" % site, None)
            if f.source == "disasm":
                self._issue("no_stack_info", f, "no .ci/.su: frame %d bytes%s estimated from the disassembly (push/vpush/sub sp)" % (f.frame, " (dynamic)" if f.disasm_dynamic else ""), ("disasm", ""), fatal=False)
        for key, info in self.scc_info.items():
            members = ", ".join(self.funcs[a].display for a in info["members"][:6])
            if info["bound"] is None:
                self.issues.append({"kind": "recursion", "function": members, "fatal": True, "resolved_by": None,
                                    "detail": info["detail"]})
            else:
                self.issues.append({"kind": "recursion", "function": members, "fatal": False,
                                    "resolved_by": info["why"], "detail": info["detail"]})

    def _issue(self, kind, f, detail, resolution, fatal=None):
        if fatal is None:
            fatal = resolution is None
        self.issues.append({"kind": kind, "function": f.display, "detail": detail, "fatal": fatal,
                            "resolved_by": (resolution[1] or resolution[0]) if resolution else None})

    def _single(self, a, depth, nxt):
        f = self.funcs[a]
        fr, _ = self.frame_of(f)
        if f.allowance is not None:
            depth[a] = fr
            nxt[a] = None
            return
        best, bn = 0, None
        for b in self.edges(f):
            if depth[b] > best or bn is None and depth[b] == best and best > 0:
                best, bn = depth[b], b
        unresolved = [s for s in f.indirect_sites if s not in f.resolved_indirect]
        if unresolved:
            best, bn = INF, ("indirect", unresolved[0])
        depth[a] = fr + best
        nxt[a] = bn if fr != INF else ("dynamic", None)

    def _cycle(self, comp, depth, nxt):
        members = set(comp)
        key = min(comp)
        guarded = set()
        bound = 0
        whys = []
        for addrs, n, why, _i in self.recursion_bounds:
            g = addrs & members
            if g:
                guarded |= g
                bound += n
                whys.append(why)
        frames = {}
        for a in comp:
            frames[a] = self.frame_of(self.funcs[a])[0]
        info = {"members": sorted(comp, key=lambda x: self.funcs[x].display), "bound": None, "why": None}
        self.scc_info[key] = info
        names = sorted(self.funcs[a].display for a in comp)
        # Exit depth of each member: deepest callee outside the cycle (already computed).
        exit_d, exit_n = {}, {}
        for a in comp:
            f = self.funcs[a]
            best, bn = 0, None
            for b in self.edges(f):
                if b not in members and depth[b] > best:
                    best, bn = depth[b], b
            if any(s not in f.resolved_indirect for s in f.indirect_sites):
                best, bn = INF, ("indirect", None)
            exit_d[a], exit_n[a] = best, bn
        unguarded = members - guarded
        inner = tarjan(unguarded, lambda a: [b for b in self.edges(self.funcs[a]) if b in unguarded])
        bad = [c for c in inner if len(c) > 1 or c[0] in self.edges(self.funcs[c[0]])]
        if not guarded or bad:
            cyc = bad[0] if (guarded and bad) else comp
            info["detail"] = "recursion through %s%s" % (", ".join(sorted(self.funcs[a].display for a in cyc)[:6]),
                                                       " (a cycle that avoids the annotated functions)" if guarded else
                                                       " with no recursion_depth annotation")
            for a in comp:
                depth[a] = INF
                nxt[a] = ("scc", key)
            return
        # Longest paths in the acyclic unguarded part (reverse topological order from tarjan).
        uchain, uexit = {}, {}
        for c in inner:
            a = c[0]
            su = [b for b in self.edges(self.funcs[a]) if b in unguarded]
            uchain[a] = frames[a] + max([uchain[b] for b in su] + [0])
            uexit[a] = frames[a] + max([uexit[b] for b in su] + [exit_d[a]])
        level = max(frames[g] + max([uchain[b] for b in self.edges(self.funcs[g]) if b in unguarded] + [0])
                    for g in guarded)
        prefix = max([uchain[a] for a in unguarded] + [0])
        tail = max(max([exit_d[g]] + [uexit[b] for b in self.edges(self.funcs[g]) if b in unguarded])
                   for g in guarded)
        total = prefix + bound * level + tail
        info.update(bound=bound, why="; ".join(whys), level=level, prefix=prefix, tail=tail,
                    detail="recursion through %s bounded at %d levels x %d bytes/level (+%d entry, +%d exit)"
                    % (", ".join(names[:6]), bound, level, prefix, tail))
        # Deepest exit for the chain display.
        ex = max(comp, key=lambda a: exit_d[a])
        info["exit"] = exit_n[ex]
        for a in comp:
            depth[a] = total
            nxt[a] = ("scc", key)

    def chain(self, root):
        out = []
        a = root
        seen = set()
        while a is not None and not isinstance(a, tuple) and a not in seen:
            seen.add(a)
            f = self.funcs[a]
            fr, _ = self.frame_of(f)
            item = {"function": f.display, "frame_bytes": None if fr == INF else fr, "source": f.source}
            if f.allowance is not None:
                item["source"] = "allowance"
            if f.qual == "dynamic" and f.dyn_bound is None:
                item["note"] = "dynamic frame, unbounded"
            out.append(item)
            n = self.nxt.get(a)
            if isinstance(n, tuple):
                if n[0] == "scc":
                    info = self.scc_info[n[1]]
                    out[-1]["note"] = "enters recursion"
                    out.append({"function": "[recursion: %s]" % ", ".join(self.funcs[m].display for m in info["members"][:4]),
                                "frame_bytes": None if info["bound"] is None else info["bound"] * info["level"],
                                "source": "annotation" if info["bound"] is not None else None,
                                "note": info["detail"]})
                    a = info.get("exit")
                    continue
                if n[0] == "indirect":
                    out.append({"function": "[unresolved indirect call]", "frame_bytes": None, "source": None,
                                "note": n[1] or ""})
                break
            a = n
        return out


def tarjan(nodes, succ):
    """Strongly connected components, callees' components first (iterative Tarjan)."""
    index, low, on, st, out = {}, {}, set(), [], []
    counter = [0]
    for v0 in sorted(nodes):
        if v0 in index:
            continue
        work = [(v0, iter(sorted(b for b in succ(v0) if b in nodes)))]
        index[v0] = low[v0] = counter[0]
        counter[0] += 1
        st.append(v0)
        on.add(v0)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    st.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(b for b in succ(w) if b in nodes))))
                    advanced = True
                    break
                elif w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = st.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out
