"""The fleet's CAN bus from Python: python-can carries the frames, can_dbc/fleet.dbc (read with
canmatrix) says what they mean, and the E2E protection of every frame (CRC-8 + alive counter,
can_dbc/README.md) is checked on receive and computed on send, so a Python program is a node
like any firmware one.

    bus = FleetBus.open("vcan0", families=["SIM_Sync", "MON_Robustness"])   # BusUnreachable
    frame = bus.receive(timeout_s=1.0)      # Frame(family, instance, signals) or None
    bus.send("UGV_Setpoint", 1, VelX=0.5, VelY=-0.2, TickEcho=17)

Frames that fail a check (unknown ID, DLC, CRC, repeated or skipped alive counter, a value
outside the DBC range) are
dropped, counted in bus.rejects by reason, and the first few of each reason are reported on
stderr. Values to send are checked against the DBC's range and finiteness first (ValueError):
nothing out of range or NaN goes on the bus.

canmatrix gives the signal layout (start bit, length, sign, factor, offset, range); packing is
done here, like the C++ codecs (round to nearest, little-endian from bit 0): canmatrix 0.9.5's
Frame.encode takes raw integers, and its decode costs ~100 us a frame, too slow to follow the
bus under User-Mode Linux. tests/pyfleet checks this packing against canmatrix's decode.
The layout is cached by the DBC's content hash (load_dbc), since Python under User-Mode Linux
needs about a minute to import canmatrix and read the DBC.
"""
import contextlib
import errno
import hashlib
import json
import os
import io
import logging
import math
import socket
import sys
import types
import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

logging.getLogger("canmatrix").setLevel(logging.ERROR)  # silences its optional-format notices
logging.getLogger("can").setLevel(logging.ERROR)         # python-can's own warnings: we report
# python-can 4.1 on Python 3.11 warns about its entry-point lookup on every bus it opens.
warnings.filterwarnings("ignore", category=DeprecationWarning, module=r"can\.interfaces")



def _import_canmatrix():
    """canmatrix with its DBC reader only. "import canmatrix" imports every format it knows; the
    spreadsheet, YAML and XML back-ends alone cost more than the rest (seconds under User-Mode
    Linux, where Python runs some 50 times slower). Their imports fail at once while canmatrix
    loads (it skips a format it cannot import) and are unblocked afterwards."""
    if "canmatrix.formats" in sys.modules:
        return sys.modules["canmatrix.formats"]
    blocked = [m for m in ("xlrd", "xlwt", "xlsxwriter", "openpyxl", "yaml", "lxml") if m not in sys.modules]
    sys.modules.update({m: None for m in blocked})
    try:
        import canmatrix.formats
    finally:
        for m in blocked:
            if sys.modules.get(m, 0) is None:
                del sys.modules[m]
    return canmatrix.formats


def _import_python_can():
    """python-can 4.1 imports pkg_resources (a scan of every installed package: a third of its
    import time) only to look up third-party log-file plugins, which nothing here uses: a stub
    stands in while it loads."""
    if "can" in sys.modules:
        return sys.modules["can"]
    stub = None
    if "pkg_resources" not in sys.modules:
        stub = types.ModuleType("pkg_resources")
        stub.iter_entry_points = lambda group, name=None: iter(())
        sys.modules["pkg_resources"] = stub
    try:
        import can
    finally:
        if stub is not None and sys.modules.get("pkg_resources") is stub:
            del sys.modules["pkg_resources"]
    return can

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_DBC = ROOT / "can_dbc" / "fleet.dbc"
ALIVE_MODULO = 16
EXIT_BUS_UNREACHABLE = 3  # as tools/vcan's "no vcan possible"


class BusUnreachable(Exception):
    """The CAN interface cannot be opened; str() says which and why, in one line."""


def crc8_sae_j1850(data):
    """CRC-8/SAE-J1850: poly 0x1D, init 0xFF, xorout 0xFF, not reflected (check value 0x4B)."""
    crc = 0xFF
    for b in bytes(data):
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def crc8_e2e(can_id, data):
    """Byte 0 of every fleet frame (firmware/core/e2e.hpp): the CRC over the Data ID (the
    CAN ID, low byte first) and data[1:]."""
    return crc8_sae_j1850(bytes([can_id & 0xFF, (can_id >> 8) & 0xFF]) + bytes(data[1:]))


@dataclass(frozen=True)
class SignalLayout:
    name: str
    start_bit: int
    length: int
    signed: bool
    factor: float
    offset: float
    minimum: float
    maximum: float
    values: tuple = ()  # ((raw, name), ...): the signal's DBC value table (VAL_)

    def decode(self, payload_int):
        raw = (payload_int >> self.start_bit) & ((1 << self.length) - 1)
        if self.signed and raw & (1 << (self.length - 1)):
            raw -= 1 << self.length
        return raw * self.factor + self.offset

    def encode(self, value):
        """Raw bits of a physical value; ValueError if NaN/inf or outside the DBC range."""
        if not math.isfinite(value):
            raise ValueError(f"{self.name}: {value} is not finite")
        # Half a step of slack at the ends, as the C++ codecs round before the range check.
        half = abs(self.factor) / 2
        if not (self.minimum - half <= value <= self.maximum + half):
            raise ValueError(f"{self.name}: {value} outside [{self.minimum}, {self.maximum}]")
        raw = int(math.floor((value - self.offset) / self.factor + 0.5))
        lo, hi = (-(1 << (self.length - 1)), (1 << (self.length - 1)) - 1) if self.signed else (0, (1 << self.length) - 1)
        raw = min(max(raw, lo), hi)
        return (raw & ((1 << self.length) - 1)) << self.start_bit


@dataclass(frozen=True)
class MessageLayout:
    name: str
    can_id: int
    dlc: int
    family: str
    instance: int
    signals: tuple  # SignalLayout, in DBC order

    def decode(self, data):
        value = int.from_bytes(bytes(data), "little")
        return {s.name: s.decode(value) for s in self.signals}

    def encode(self, values):
        """DLC bytes with every signal of values (physical) and the rest zero; no CRC yet."""
        unknown = set(values) - {s.name for s in self.signals}
        if unknown:
            raise ValueError(f"{self.name}: no signal {', '.join(sorted(unknown))}")
        bits = 0
        for s in self.signals:
            if s.name in values:
                bits |= s.encode(float(values[s.name]))
        return bits.to_bytes(self.dlc, "little")


def _cache_file(raw):
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "pyfleet" / f"dbc-{hashlib.sha256(raw).hexdigest()[:32]}.json"


def load_dbc(path=DEFAULT_DBC, cache=True):
    """{can_id: MessageLayout} of every message of the DBC, read with canmatrix. FleetFamily
    and FleetInstance group the per-vehicle IDs (base + index). The layout is cached by the
    DBC's content hash (~/.cache/pyfleet/, or $XDG_CACHE_HOME): reading the DBC with canmatrix
    takes ~0.3 s, a minute under User-Mode Linux. cache=False reads the DBC."""
    raw = Path(path).read_bytes()
    if cache:
        try:
            rows = json.loads(_cache_file(raw).read_text())
            return {m["can_id"]: MessageLayout(m["name"], m["can_id"], m["dlc"], m["family"], m["instance"],
                                               tuple(SignalLayout(*s[:-1], tuple(tuple(p) for p in s[-1]))
                                                     for s in m["signals"])) for m in rows}
        except (OSError, ValueError, KeyError, TypeError):
            pass  # no cache yet (or unreadable): read the DBC
    out = _load_dbc_with_canmatrix(path)
    if cache:
        try:
            f = _cache_file(raw)
            f.parent.mkdir(parents=True, exist_ok=True)
            tmp = f.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(json.dumps([dict(name=m.name, can_id=m.can_id, dlc=m.dlc, family=m.family,
                                            instance=m.instance, signals=[list(vars(s).values()) for s in m.signals])
                                       for m in out.values()]))
            tmp.replace(f)  # atomic: a reader sees the whole file or none
        except OSError:
            pass  # a read-only home: no cache, nothing lost but time
    return out


def _load_dbc_with_canmatrix(path):
    formats = _import_canmatrix()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):  # canmatrix prints the lines it cannot parse
        db = formats.loadp_flat(str(path))
    out = {}
    for f in db.frames:
        if (f.attribute("SecOcAuthOf", db) or "").strip('"'):
            continue  # a SecOC authenticator (firmware/secoc): a MAC, no E2E header; not spoken here
        family = f.attribute("FleetFamily", db) or f.name
        family = family.strip('"') if isinstance(family, str) else f.name
        instance = int(f.attribute("FleetInstance", db) or 0)
        sigs = []
        for s in f.signals:
            if not s.is_little_endian:
                raise ValueError(f"{path}: {f.name}.{s.name} is big-endian; the fleet's frames are little-endian")
            sigs.append(SignalLayout(s.name, int(s.start_bit), int(s.size), bool(s.is_signed), float(s.factor),
                                     float(s.offset), float(s.min), float(s.max),
                                     tuple(sorted((int(k), str(v)) for k, v in (s.values or {}).items()))))
        can_id = f.arbitration_id.id
        out[can_id] = MessageLayout(f.name, can_id, int(f.size), family, instance, tuple(sigs))
    if not out:
        raise ValueError(f"{path}: no messages (not a DBC?)")
    return out


def signal_layout(messages, family, signal):
    """The SignalLayout of family.signal (every instance of a family has the same)."""
    for m in messages.values():
        if m.family == family:
            for s in m.signals:
                if s.name == signal:
                    return s
    raise KeyError(f"{family}.{signal}: no such signal in the DBC")


def value_table(messages, family, signal):
    """{raw: name} of a signal's DBC value table (VAL_): what its codes and special values mean."""
    return dict(signal_layout(messages, family, signal).values)


def named_value(messages, family, signal, name):
    """The physical value the DBC's value table names `name` (e.g. MON_Verdict.Agent "aggregate")."""
    s = signal_layout(messages, family, signal)
    for raw, n in s.values:
        if n == name:
            return raw * s.factor + s.offset
    raise KeyError(f"{family}.{signal}: no value named {name} in the DBC")


@dataclass
class Frame:
    """One accepted frame: physical values by signal name (Crc8 and AliveCounter included)."""
    family: str
    instance: int
    signals: dict
    can_id: int
    timestamp_s: float


@dataclass
class FleetBus:
    """A python-can bus plus the fleet's DBC and E2E checks. Create with FleetBus.open()."""
    bus: object
    messages: dict
    iface: str
    max_counter_delta: int = 1
    rejects: Counter = field(default_factory=Counter)
    lost_frames: int = 0  # inferred from alive counter gaps
    diagnostics_per_reason: int = 3
    _rx_counter: dict = field(default_factory=dict)
    _tx_counter: dict = field(default_factory=dict)
    _by_family: dict = field(default_factory=dict)

    @classmethod
    def open(cls, iface="vcan0", families=None, dbc=DEFAULT_DBC, max_counter_delta=1, receive_buffer_bytes=8 << 20):
        """Opens iface through python-can's socketcan interface. families: the frame families to
        receive, each a family name (all its IDs) or (family, instance) (one ID); kernel filters,
        None = every frame. max_counter_delta:
        the alive counter jump still accepted (1 = every frame, as the lockstep nodes; a
        passive listener may allow more and count the gap as lost frames).
        Raises BusUnreachable when the interface cannot be used."""
        messages = load_dbc(dbc)
        filters = None
        if families is not None:
            filters = []
            for fam in families:
                fam, inst = fam if isinstance(fam, tuple) else (fam, None)
                ids = sorted(m.can_id for m in messages.values()
                             if m.family == fam and (inst is None or m.instance == inst))
                if not ids:
                    raise ValueError(f"no frame family {fam} (instance {inst}) in {dbc}")
                # One exact filter per ID: a family's block is not always a power of two.
                filters += [{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in ids]
        bus = open_socketcan(iface, filters, receive_buffer_bytes)
        fb = cls(bus=bus, messages=messages, iface=iface, max_counter_delta=max_counter_delta)
        for m in messages.values():
            fb._by_family[(m.family, m.instance)] = m
        return fb

    def layout(self, family, instance=0):
        return self._by_family[(family, instance)]

    def receive(self, timeout_s=None):
        """The next accepted frame, or None when nothing (acceptable) came within timeout_s."""
        while True:
            try:
                msg = self.bus.recv(timeout_s)
            except OSError as e:
                raise BusUnreachable(f"{self.iface}: receive failed: {e.strerror or e}") from e
            if msg is None:
                return None
            frame = self.check(msg.arbitration_id, bytes(msg.data), msg.is_extended_id, msg.timestamp)
            if frame is not None:
                return frame

    def check(self, can_id, data, extended=False, timestamp_s=0.0):
        """Decodes and E2E-checks one frame; None (counted, reported) if it fails a check."""
        m = None if extended else self.messages.get(can_id)
        if m is None:
            return self._reject("unknown_id", can_id, "not a frame of the DBC")
        if len(data) != m.dlc:
            return self._reject("dlc", can_id, f"{m.name}: DLC {len(data)}, the DBC says {m.dlc}")
        if data[0] != crc8_e2e(can_id, data):
            return self._reject("crc", can_id, f"{m.name}: CRC 0x{data[0]:02X}, expected 0x{crc8_e2e(can_id, data):02X}")
        values = m.decode(data)
        for sig in m.signals:  # raw values the DBC's range excludes (e.g. Phase 3), as the C++ codecs' OutOfRange
            if not sig.minimum - abs(sig.factor) / 2 <= values[sig.name] <= sig.maximum + abs(sig.factor) / 2:
                return self._reject("out_of_range", can_id, f"{m.name}.{sig.name} = {values[sig.name]:g} outside "
                                    f"[{sig.minimum:g}, {sig.maximum:g}]")
        counter = data[1] & 0x0F  # only a frame that passed every other check touches the counter
        last = self._rx_counter.get(can_id)
        self._rx_counter[can_id] = counter  # a rejected jump re-synchronises (core::AliveCounterRx)
        if last is not None:
            delta = (counter - last) % ALIVE_MODULO
            if delta == 0:
                self._rx_counter[can_id] = last
                return self._reject("repeated", can_id, f"{m.name}: alive counter {counter} repeated")
            self.lost_frames += delta - 1
            if delta > self.max_counter_delta:
                return self._reject("skipped", can_id, f"{m.name}: alive counter {last} -> {counter}")
        return Frame(m.family, m.instance, values, can_id, timestamp_s)

    def _reject(self, reason, can_id, text):
        self.rejects[reason] += 1
        if self.rejects[reason] <= self.diagnostics_per_reason:
            more = " (further ones counted only)" if self.rejects[reason] == self.diagnostics_per_reason else ""
            print(f"pyfleet: rejected frame 0x{can_id:03X}: {text}{more}", file=sys.stderr)
        return None

    def send(self, family, instance, **values):
        """Sends one frame of family/instance with these physical values (others zero), its
        alive counter (+1 per transmission of the ID) and CRC. ValueError before anything is
        sent if a value is NaN or out of range; BusUnreachable if the interface refuses it."""
        can = _import_python_can()
        m = self.layout(family, instance)
        counter = self._tx_counter.get(m.can_id, 0)
        values = dict(values, AliveCounter=counter, Crc8=0)
        data = bytearray(m.encode(values))
        data[0] = crc8_e2e(m.can_id, data)
        try:
            self.bus.send(can.Message(arbitration_id=m.can_id, data=bytes(data), is_extended_id=False))
        except can.CanError as e:
            raise BusUnreachable(f"{self.iface}: send of {m.name} failed: {e}") from e
        self._tx_counter[m.can_id] = (counter + 1) % ALIVE_MODULO  # only once really sent

    def close(self):
        self.bus.shutdown()


def open_socketcan(iface, filters=None, receive_buffer_bytes=8 << 20):
    """A python-can socketcan bus on iface, or BusUnreachable with the reason."""
    try:
        can = _import_python_can()
    except ImportError as e:
        raise BusUnreachable(f"python-can is missing ({e}): apt-get install python3-can, run with /usr/bin/python3")
    if not hasattr(socket, "AF_CAN"):
        raise BusUnreachable("this Python has no AF_CAN sockets (SocketCAN is Linux only)")
    if not Path("/sys/class/net", iface).exists():
        raise BusUnreachable(f"CAN bus unreachable: no network interface {iface} (run under tools/vcan, which brings up vcan0)")
    try:
        bus = can.Bus(interface="socketcan", channel=iface, can_filters=filters, receive_own_messages=False)
    except (OSError, can.CanError) as e:
        err = getattr(e, "errno", None) or getattr(getattr(e, "__cause__", None), "errno", None)
        why = {errno.EAFNOSUPPORT: "the kernel has no CAN support (AF_CAN); run under tools/vcan",
               errno.ENODEV: "no such device",
               errno.ENETDOWN: "the interface is down (ip link set up dev " + iface + ")"}.get(err, str(e))
        raise BusUnreachable(f"CAN bus unreachable: cannot open {iface}: {why}") from e
    # Lockstep bursts (a tick's states) must not overflow a slow Python reader's socket.
    sock = getattr(bus, "socket", None)
    if sock is not None and receive_buffer_bytes:
        for opt in (getattr(socket, "SO_RCVBUFFORCE", None), socket.SO_RCVBUF):
            if opt is None:
                continue
            try:
                sock.setsockopt(socket.SOL_SOCKET, opt, receive_buffer_bytes)
                break
            except OSError:
                continue
    return bus
