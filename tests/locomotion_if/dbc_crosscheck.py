#!/usr/bin/python3
"""DBC cross-check: footing.dbc (read by Debian's canmatrix) against our C++ codec.

  dbc_crosscheck.py <footing.dbc> <loco_dbc_peer executable>

(a) the DBC's messages, ids, data ids, cycle times, timeouts and signal limits equal the
    codec's (loco_dbc_peer info), and every signal exists on both sides;
(b) every frame the C++ codec encodes (each signal at min, mid, max) decodes in canmatrix
    to the same physical values, with the alive counter in place and a CRC that this
    script computes independently (CRC-8 SAE J1850 over data id low, high, bytes 1..7);
(c) frames canmatrix encodes (each signal at the DBC's min, mid, max) decode in the C++
    codec to the same values; and a frame with a broken CRC or an undefined class value
    is refused.
Exits 1 listing every mismatch.
"""
import subprocess
import sys
from decimal import Decimal

import canmatrix.formats


def crc8_j1850(data, crc=0xFF):
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def e2e_crc(data_id, frame):
    return crc8_j1850(bytes([data_id & 0xFF, data_id >> 8]) + bytes(frame[1:8])) ^ 0xFF


def is_e2e(name):
    return "crc" in name or "counter" in name


def main():
    dbc_path, peer = sys.argv[1], sys.argv[2]
    errors = []
    frames_checked = 0

    assert crc8_j1850(b"123456789") ^ 0xFF == 0x4B, "Python CRC-8 check value"

    db = canmatrix.formats.loadp_flat(dbc_path)
    by_name = {f.name: f for f in db.frames}

    # (a) tables
    info = subprocess.run([peer, "info"], check=True, capture_output=True, text=True).stdout.splitlines()
    cpp_messages = {}
    cpp_signals = {}
    for line in info:
        parts = line.split()
        if parts[0] == "message":
            name, can_id, data_id, cycle, timeout = parts[1], *map(int, parts[2:])
            cpp_messages[name] = (can_id, data_id, cycle, timeout)
            cpp_signals[name] = {}
        else:
            cpp_signals[parts[1]][parts[2]] = (Decimal(parts[3]), Decimal(parts[4]))
    if set(cpp_messages) != set(by_name):
        errors.append(f"messages differ: codec {sorted(cpp_messages)} dbc {sorted(by_name)}")
    for name, (can_id, data_id, cycle, timeout) in cpp_messages.items():
        f = by_name.get(name)
        if f is None:
            continue
        dbc = (f.arbitration_id.id, int(f.attribute("FootingDataId")), int(f.attribute("GenMsgCycleTime")),
               int(f.attribute("FootingTimeoutMs")))
        if dbc != (can_id, data_id, cycle, timeout) or f.size != 8 or f.arbitration_id.extended:
            errors.append(f"{name}: codec (id, data id, cycle, timeout) {(can_id, data_id, cycle, timeout)}, dbc {dbc}")
        dbc_sigs = {s.name: s for s in f.signals if not is_e2e(s.name)}
        if set(dbc_sigs) != set(cpp_signals[name]):
            errors.append(f"{name}: signals differ: codec {sorted(cpp_signals[name])} dbc {sorted(dbc_sigs)}")
        for sname, (lo, hi) in cpp_signals[name].items():
            s = dbc_sigs.get(sname)
            if s is not None and (Decimal(s.min) != lo or Decimal(s.max) != hi):
                errors.append(f"{name}.{sname}: codec limits [{lo}, {hi}], dbc [{s.min}, {s.max}]")
            if s is not None and not s.unit:
                errors.append(f"{name}.{sname}: no unit in the DBC")
        e2e = [s.name for s in f.signals if is_e2e(s.name)]
        if len(e2e) != 2:
            errors.append(f"{name}: expected one crc and one counter signal, found {e2e}")

    # (b) C++ encodes, canmatrix decodes
    out = subprocess.run([peer, "encode"], check=True, capture_output=True, text=True).stdout.splitlines()
    for line in out:
        parts = line.split()
        name, can_id, data = parts[1], int(parts[2]), bytes.fromhex(parts[3])
        expected = dict(p.split("=") for p in parts[4:])
        f = by_name[name]
        if f.arbitration_id.id != can_id:
            errors.append(f"{name}: frame id {can_id:#x}, dbc {f.arbitration_id.id:#x}")
        decoded = f.decode(data)
        data_id = int(f.attribute("FootingDataId"))
        for s in f.signals:
            got = decoded[s.name]
            if "crc" in s.name:
                if got.raw_value != e2e_crc(data_id, data):
                    errors.append(f"{name} {parts[3]}: crc {got.raw_value:#04x}, expected {e2e_crc(data_id, data):#04x}")
            elif "counter" in s.name:
                if got.raw_value != int(expected["counter"]):
                    errors.append(f"{name} {parts[3]}: counter {got.raw_value}, expected {expected['counter']}")
            elif Decimal(got.phys_value) != Decimal(expected[s.name]):
                errors.append(f"{name} {parts[3]}: {s.name} canmatrix {got.phys_value}, codec {expected[s.name]}")
        frames_checked += 1

    # (c) canmatrix encodes, C++ decodes
    requests = []
    for f in db.frames:
        data_id = int(f.attribute("FootingDataId"))
        sigs = [s for s in f.signals if not is_e2e(s.name)]
        base = {s.name: s.min for s in sigs}
        for i, s in enumerate(sigs):
            raw_lo = int(s.phys2raw(Decimal(s.min)))
            raw_hi = int(s.phys2raw(Decimal(s.max)))
            base[s.name] = Decimal(s.raw2phys((raw_lo + (i * 5 + 1) % (raw_hi - raw_lo + 1))))
        counter = 0
        for s in sigs:
            raw_lo, raw_hi = int(s.phys2raw(Decimal(s.min))), int(s.phys2raw(Decimal(s.max)))
            for raw in (raw_lo, (raw_lo + raw_hi) // 2, raw_hi):
                values = dict(base)
                values[s.name] = Decimal(s.raw2phys(raw))
                raw_values = {k: f.signal_by_name(k).phys2raw(v) for k, v in values.items()}
                for e in f.signals:
                    if "counter" in e.name:
                        raw_values[e.name] = counter
                    elif "crc" in e.name:
                        raw_values[e.name] = 0
                data = bytearray(f.encode(raw_values))
                data[0] = e2e_crc(data_id, data)
                requests.append((f, bytes(data), values, counter, "ok"))
                counter = (counter + 1) % 16
        # a broken CRC and an undefined enumeration value must be refused
        data = bytearray(requests[-1][1])
        data[0] ^= 0x01
        requests.append((f, bytes(data), None, None, "bad_crc"))
        enum_sig = next(s for s in sigs if s.values and int(s.phys2raw(s.max)) < 2 ** s.size - 1)
        raw_values = {k: f.signal_by_name(k).phys2raw(v) for k, v in base.items()}
        raw_values[enum_sig.name] = int(enum_sig.phys2raw(enum_sig.max)) + 1
        for e in f.signals:
            if is_e2e(e.name):
                raw_values[e.name] = 0
        data = bytearray(f.encode(raw_values))
        data[0] = e2e_crc(data_id, data)
        requests.append((f, bytes(data), None, None, "invalid_value"))

    stdin = "".join(f"{f.arbitration_id.id:X} {data.hex().upper()}\n" for f, data, _, _, _ in requests)
    replies = subprocess.run([peer, "decode"], input=stdin, check=True, capture_output=True,
                             text=True).stdout.splitlines()
    if len(replies) != len(requests):
        errors.append(f"decode: {len(requests)} frames sent, {len(replies)} replies")
    for (f, data, values, counter, want), reply in zip(requests, replies):
        parts = reply.split()
        if parts[0] != want:
            errors.append(f"{f.name} {data.hex()}: codec says {parts[0]}, expected {want}")
            continue
        frames_checked += 1
        if want != "ok":
            continue
        got = dict(p.split("=") for p in parts[1:])
        if int(got["counter"]) != counter:
            errors.append(f"{f.name} {data.hex()}: counter {got['counter']}, expected {counter}")
        for k, v in values.items():
            if Decimal(got[k]) != v:
                errors.append(f"{f.name} {data.hex()}: {k} codec {got[k]}, canmatrix {v}")

    for e in errors:
        print("MISMATCH", e)
    print(f"dbc cross-check: {len(db.frames)} messages, {frames_checked} frames checked, {len(errors)} mismatches")
    return 1 if errors or frames_checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
