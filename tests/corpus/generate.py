#!/usr/bin/env python3
"""Regenerate the fuzz corpus of bad input (issue 13 item 6).

scenes/*.toml: mutations of the shipped scene files (studies/scenes/), each malformed: TOML
that does not parse, wrong types, unknown keys and tables, values out of range, truncations,
bytes that are not UTF-8.
checkpoints/*.bin: mutations of base-checkpoint.bin (a FLIP checkpoint of uniform.toml on
4 x 4 cells, written by `flipmhd run` on SIGTERM): truncations, flipped bytes in every field
and section, other format versions and section counts, lengths that lie, and sections whose
CRC-32 is recomputed after the change (another scene, swapped or shortened states), so that
the decoder behind the checksum is tried too.

Every file is checked against the binary: `flipmhd run FILE` (scenes) or `flipmhd run
--resume DIR` with the file as DIR/checkpoint.bin must exit 2 within 20 s; a candidate that
does not is dropped and reported. studies/tests/corpus.rs runs the committed files.

Usage, from the repository root after `cargo build --release`:
    python3 tests/corpus/generate.py [--base-only]
"""
import os
import random
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HERE = os.path.join(ROOT, "tests", "corpus")
BIN = os.path.join(ROOT, "target", "release", "flipmhd")
SCENES = os.path.join(ROOT, "studies", "scenes")


def exit_status(args, cwd=ROOT):
    try:
        p = subprocess.run([BIN] + args, cwd=cwd, capture_output=True, timeout=20)
        return p.returncode, p.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired:
        return None, "timeout"


def scene_mutations(name, text):
    """(tag, bytes) of malformed variants of one scene file."""
    out = []
    lines = text.splitlines(keepends=True)
    gen = next((l for l in lines if l.startswith("generator")), None)
    header = text.index("[scene]")
    out.append(("truncated-header", text[: header + 4].encode()))
    out.append(("unclosed-string", text.replace('generator = "', 'generator = "x', 1).replace('"\n', "\n", 1).encode()))
    if gen:
        out.append(("bare-generator", text.replace(gen, gen.replace('"', ""), 1).encode()))
        out.append(("no-generator", text.replace(gen, "", 1).encode()))
        out.append(("unknown-generator", text.replace(gen, 'generator = "no_such_scene"\n', 1).encode()))
    out.append(("unknown-table", (text + "\n[bogus]\nx = 1\n").encode()))
    out.append(("duplicate-table", (text + "\n[scene]\nt_end = 1.0\n").encode()))
    out.append(("t_end-negative", text.replace("[scene]\n", "[scene]\nt_end = -1.0\n", 1).encode() if "t_end" not in text
                else "".join("t_end = -1.0\n" if l.startswith("t_end") else l for l in lines).encode()))
    out.append(("t_end-nan", "".join("t_end = nan\n" if l.startswith("t_end") else l for l in lines).encode()
                if "t_end" in text else text.replace("[scene]\n", "[scene]\nt_end = nan\n", 1).encode()))
    out.append(("not-utf8", text.encode()[: len(text) // 2] + b"\xff\xfe\x00garbage" + text.encode()[len(text) // 2:]))
    extra = {
        "nx-string": "[mesh]\nnx = \"thirty\"\n",
        "nx-negative": "[mesh]\nnx = -3\n",
        "nx-one": "[mesh]\nnx = 1\n",
        "unknown-side": "[mesh]\nboundary = { x = \"sticky\" }\n",
        "extent-decreasing": "[mesh]\nextent = [[1.0, 0.0], [0.0, 1.0]]\n",
        "perturb-large": "[mesh]\nperturb = 0.3\n",
        "unknown-mesh-key": "[mesh]\ncells = 10\n",
        "courant-zero": "[method]\ncourant = 0.0\n",
        "theta-two": "[method]\ntheta = 2.0\n",
        "unknown-method": "[method]\nkind = \"upwind\"\n",
        "ppc-zero": "[method]\nkind = \"flip\"\nppc = [0, 3]\n",
        "unknown-method-key": "[method]\nkind = \"ppm\"\nbogus = 1\n",
        "gamma-one": "[physics]\ngamma = 1.0\n",
        "eta-negative": "[physics]\neta = -1.0\n",
        "gravity-scalar": "[physics]\ngravity = 1.0\n",
        "snapshot-negative": "[output]\nsnapshots = [-1.0]\n",
        "every-zero": "[output]\nevery = 0.0\n",
        "checkpoint-zero-steps": "[output]\ncheckpoint_every = { steps = 0 }\n",
        "checkpoint-word": "[output]\ncheckpoint_every = \"often\"\n",
        "unknown-param": "[scene.params]\nno_such_parameter = 1.0\n",
    }
    for tag, block in extra.items():
        table = block.splitlines()[0]
        body = block[len(table) + 1:]
        if table + "\n" in text and not text.count(table + "\n") > 1:
            # Put the key into the existing table (a second [table] would be a duplicate).
            key = body.split("=")[0].strip()
            kept = text.split(table + "\n", 1)
            rest = "".join(l for l in kept[1].splitlines(keepends=True) if not l.startswith(key + " ") and not l.startswith(key + "="))
            out.append((tag, (kept[0] + table + "\n" + body + rest).encode()))
        else:
            out.append((tag, (text + "\n" + block).encode()))
    return out


def write_scenes(rng):
    target = os.path.join(HERE, "scenes")
    shutil.rmtree(target, ignore_errors=True)
    os.makedirs(target)
    kept, dropped = 0, []
    candidates = []
    for name in sorted(os.listdir(SCENES)):
        if not name.endswith(".toml"):
            continue
        text = open(os.path.join(SCENES, name)).read()
        for tag, data in scene_mutations(name, text):
            candidates.append((f"{name[:-5]}--{tag}.toml", data))
    rng.shuffle(candidates)
    # A spread of every mutation over the scenes, bounded to keep the test short.
    per_tag = {}
    for fname, data in candidates:
        tag = fname.split("--", 1)[1]
        if per_tag.get(tag, 0) >= 3:
            continue
        path = os.path.join(target, fname)
        with open(path, "wb") as f:
            f.write(data)
        with tempfile.TemporaryDirectory() as tmp:
            code, err = exit_status(["run", path, "--out", os.path.join(tmp, "out"), "--set", "output.figures=false"])
        if code == 2 and len(err.strip().splitlines()) == 1:
            kept += 1
            per_tag[tag] = per_tag.get(tag, 0) + 1
        else:
            dropped.append((fname, code, err.strip()[:120]))
            os.remove(path)
    print(f"scenes: kept {kept}, dropped {len(dropped)}")
    for d in dropped:
        print("  dropped", d)


def make_base():
    """A FLIP checkpoint of uniform.toml on 4 x 4 cells, one particle per cell, by SIGTERM."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        p = subprocess.Popen([BIN, "run", "studies/scenes/uniform.toml", "--out", out,
                              "--set", "mesh.nx=4", "--set", "mesh.ny=4", "--set", "method.ppc=[1, 1]",
                              "--set", "scene.t_end=1000000", "--set", "output.figures=false",
                              "--set", "output.snapshots=[0.0]", "--set", "output.every=1000.0"], cwd=ROOT, stderr=subprocess.PIPE)
        first = os.path.join(out, "snapshots", "00_t0.0000", "vmass.npy")
        while not os.path.exists(first):
            time.sleep(0.01)
        time.sleep(0.05)
        p.send_signal(signal.SIGTERM)
        assert p.wait() == 143, p.stderr.read()
        shutil.copy(os.path.join(out, "checkpoint.bin"), os.path.join(HERE, "base-checkpoint.bin"))


def sections(data):
    """(offset of the length field, length) of each section."""
    at, out = 16, []
    for _ in range(3):
        (n,) = struct.unpack_from("<Q", data, at)
        out.append((at, n))
        at += 12 + n
    return out


def with_section(data, k, new):
    """The file with section k replaced by `new` and its CRC-32 recomputed."""
    secs = sections(data)
    at, n = secs[k]
    head = data[:at] + struct.pack("<QI", len(new), zlib.crc32(new) & 0xFFFFFFFF)
    return head + new + data[at + 12 + n:]


def checkpoint_mutations(base, rng):
    out = [("empty", b""), ("text", b"[scene]\ngenerator = \"uniform\"\n"), ("magic", b"FMHDCKPX" + base[8:])]
    for v, tag in [(0, "version-0"), (1, "version-1"), (3, "version-3"), (0xFFFFFFFF, "version-max")]:
        out.append((tag, base[:8] + struct.pack("<I", v) + base[12:]))
    for n, tag in [(2, "sections-2"), (4, "sections-4")]:
        out.append((tag, base[:12] + struct.pack("<I", n) + base[16:]))
    secs = sections(base)
    for k, (at, n) in enumerate(secs):
        out.append((f"section{k}-length-huge", base[:at] + struct.pack("<Q", 2**62) + base[at + 8:]))
        out.append((f"section{k}-length-short", base[:at] + struct.pack("<Q", n - 1) + base[at + 8:]))
        out.append((f"section{k}-crc", base[:at + 8] + bytes([base[at + 8] ^ 0x55]) + base[at + 9:]))
        body = at + 12 + rng.randrange(max(n, 1))
        out.append((f"section{k}-flipped-byte", base[:body] + bytes([base[body] ^ 0x01]) + base[body + 1:]))
        out.append((f"section{k}-truncated", base[: at + 12 + n // 2]))
    for cut in [4, 10, 14, len(base) - 1]:
        out.append((f"truncated-at-{cut}", base[:cut]))
    out.append(("trailing-byte", base + b"\x00"))
    # Behind a valid CRC: the decoders and the fit checks.
    prov = base[secs[0][0] + 12: secs[0][0] + 12 + secs[0][1]]
    core = base[secs[1][0] + 12: secs[1][0] + 12 + secs[1][1]]
    back = base[secs[2][0] + 12: secs[2][0] + 12 + secs[2][1]]
    out.append(("crc-ok-scene-nx-5", with_section(base, 0, prov.replace(b"nx = 4", b"nx = 5"))))
    half = len(prov) // 2
    out.append(("crc-ok-scene-not-utf8", with_section(base, 0, prov[:half] + b"\xff\xfe" + prov[half + 2:])))
    out.append(("crc-ok-core-half", with_section(base, 1, core[: len(core) // 2])))
    out.append(("crc-ok-core-is-backend", with_section(base, 1, back)))
    out.append(("crc-ok-backend-half", with_section(base, 2, back[: len(back) // 2])))
    out.append(("crc-ok-backend-empty", with_section(base, 2, b"")))
    out.append(("crc-ok-backend-extra", with_section(base, 2, back + b"\x01")))
    return out


def write_checkpoints(rng):
    target = os.path.join(HERE, "checkpoints")
    shutil.rmtree(target, ignore_errors=True)
    os.makedirs(target)
    base = open(os.path.join(HERE, "base-checkpoint.bin"), "rb").read()
    kept, dropped = 0, []
    for tag, data in checkpoint_mutations(base, rng):
        path = os.path.join(target, f"{tag}.bin")
        with open(path, "wb") as f:
            f.write(data)
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copy(path, os.path.join(tmp, "checkpoint.bin"))
            code, err = exit_status(["run", "--resume", tmp])
        if code == 2 and len(err.strip().splitlines()) == 1:
            kept += 1
        else:
            dropped.append((tag, code, err.strip()[:160]))
            os.remove(path)
    print(f"checkpoints: kept {kept}, dropped {len(dropped)}")
    for d in dropped:
        print("  dropped", d)


def main():
    rng = random.Random(13)
    if "--base-only" in sys.argv or not os.path.exists(os.path.join(HERE, "base-checkpoint.bin")):
        make_base()
    if "--base-only" in sys.argv:
        return
    write_scenes(rng)
    write_checkpoints(rng)


if __name__ == "__main__":
    main()
