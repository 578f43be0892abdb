"""Reading gcc's stack outputs: the .ci call graphs (-fcallgraph-info=su) and .su frame sizes
(-fstack-usage) under the object dirs, and choosing the ones of objects the map file says were
linked."""
import os
import re

from elf_tools import BadInput

_CI_NODE = re.compile(r'^node: \{ title: "((?:[^"\\]|\\.)*)" label: "((?:[^"\\]|\\.)*)"')
_CI_EDGE = re.compile(r'^edge: \{ sourcename: "((?:[^"\\]|\\.)*)" targetname: "((?:[^"\\]|\\.)*)"(?: label: "((?:[^"\\]|\\.)*)")?')
_CI_GRAPH = re.compile(r'^graph: \{ title: "((?:[^"\\]|\\.)*)"')
_FRAME = re.compile(r"(\d+) bytes \(([a-z,]+)\)\s*$")


def parse_ci(path):
    """-> (source file, {title: (demangled, location, frame, qual) or None}, [(src, dst, site)])"""
    src_file = None
    nodes = {}
    edges = []
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = _CI_GRAPH.match(line)
                if m:
                    src_file = m.group(1)
                    continue
                m = _CI_NODE.match(line)
                if m:
                    title, label = m.group(1), m.group(2)
                    parts = label.split("\\n")
                    fm = _FRAME.search(label)
                    if fm:
                        nodes[title] = (parts[0], parts[1] if len(parts) > 1 else "", int(fm.group(1)), fm.group(2))
                    else:
                        nodes.setdefault(title, None)
                    continue
                m = _CI_EDGE.match(line)
                if m:
                    edges.append((m.group(1), m.group(2), m.group(3) or ""))
    except OSError as e:
        raise BadInput("cannot read %s: %s" % (path, e))
    if src_file is None:
        raise BadInput("%s is not a gcc -fcallgraph-info file" % path)
    return src_file, nodes, edges


_SU_LINE = re.compile(r"^(.*?):(\d+):(\d+):(.*)\t(\d+)\t(\S+)\s*$")


def parse_su(path):
    out = []
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = _SU_LINE.match(line.rstrip("\n"))
                if m:
                    out.append((m.group(1), "%s:%s:%s" % (m.group(1), m.group(2), m.group(3)),
                                m.group(4), int(m.group(5)), m.group(6)))
    except OSError as e:
        raise BadInput("cannot read %s: %s" % (path, e))
    return out


def find_stack_files(dirs):
    """{object stem path: {'ci': path, 'su': path}}; stem = path without .ci/.su."""
    files = {}
    for d in dirs:
        if not os.path.isdir(d):
            raise BadInput("object dir %s does not exist" % d)
        for root, _dirs, names in os.walk(d):
            if os.sep + "CMakeFiles" + os.sep + "3." in root + os.sep:  # compiler-id probes
                continue
            for n in names:
                for ext in ("ci", "su"):
                    if n.endswith("." + ext):
                        stem = os.path.abspath(os.path.join(root, n[: -len(ext) - 1]))
                        files.setdefault(stem, {})[ext] = os.path.join(root, n)
    return files


def object_stem(obj_path):
    for ext in (".obj", ".o"):
        if obj_path.endswith(ext):
            return obj_path[: -len(ext)]
    return obj_path


def select_linked(files, mapf, warnings):
    """Keep the stack files of objects the map says were linked (direct objects and archive
    members; members are found by name under CMakeFiles/<lib>.dir of the archive's library)."""
    chosen = {}
    for obj in mapf.loaded_objects:
        exact, suffix = mapf.candidates(object_stem(obj))
        hits = [s for s in exact if s in files]
        if not hits and suffix:
            hits = [s for s in files if s.endswith(suffix)]
        for stem in hits:
            chosen[stem] = files[stem]
    by_base = {}
    for stem in files:
        by_base.setdefault(os.path.basename(stem), []).append(stem)
    for archive, member in mapf.archive_members:
        base = os.path.basename(object_stem(member))
        cands = by_base.get(base, [])
        if not cands:
            continue
        lib = os.path.basename(archive)
        lib = lib[3:] if lib.startswith("lib") else lib
        lib = lib[:-2] if lib.endswith(".a") else lib
        tag = os.sep + "CMakeFiles" + os.sep + lib + ".dir" + os.sep
        narrowed = [c for c in cands if tag in c]
        pick = narrowed or cands
        if len(pick) > 1:
            warnings.append("archive member %s(%s): %d candidate stack files, all used (merged conservatively)"
                            % (os.path.basename(archive), member, len(pick)))
        for c in pick:
            chosen[c] = files[c]
    return chosen
