#!/usr/bin/env python3
"""The workspace's rust-version must be the oldest toolchain the locked dependencies allow:
the highest rust-version any of them declares. (Our own code against that version is
clippy's incompatible_msrv lint, run with -D warnings.)"""
import json
import subprocess
import sys

# The main workspace, or the one whose manifest is given (python/Cargo.toml).
manifest = sys.argv[1:2]
meta = json.loads(subprocess.check_output(
    ["cargo", "metadata", "--format-version", "1", "--locked"]
    + (["--manifest-path", manifest[0]] if manifest else [])))
ours = set(meta["workspace_members"])


def version(v):
    return tuple(int(x) for x in (v.split(".") + ["0", "0"])[:3])


deps = [(version(p["rust_version"]), p["name"], p["version"])
        for p in meta["packages"] if p["id"] not in ours and p.get("rust_version")]
needed, name, at = max(deps)
claimed = {version(p["rust_version"]) for p in meta["packages"] if p["id"] in ours}
if claimed != {needed}:
    sys.exit(f"rust-version {sorted(claimed)} is not what the locked dependencies need: "
             f"{'.'.join(map(str, needed))} ({name} {at})")
print(f"rust-version {'.'.join(map(str, needed))} (set by {name} {at})")
