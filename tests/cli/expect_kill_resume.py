#!/usr/bin/env python3
"""Kills a triaxial run with SIGKILL at several points, resumes it with --resume after each
kill until it completes, and checks that every checkpoint and series.csv is the same, byte
for byte, as those of an uninterrupted run (docs/reliability.md).

    expect_kill_resume.py ABRADE INPUT.toml OUT

The kill points come from the run's own files and messages, not from a clock, so the test
does the same on a slow machine: during sample preparation, before and after the
preparation's own checkpoint; during the first isotropic stage, before and after its own
checkpoint (the next run continues the stage from there); inside the atomic write of its
checkpoint (on the creation of the temporary file, seen through inotify); during the second
stage; inside the write of its checkpoint after the bytes went to the temporary (on its
first modification) and before the rename; during the first shear test and during the
second, after its own checkpoint. A kill inside a write must leave no file that --resume
takes: the stage's checkpoint is absent (the temporary is left, under another name) or
complete.
"""

import ctypes
import os
import select
import shutil
import signal
import subprocess
import sys
import threading
import time

IN_MODIFY = 0x2
IN_CREATE = 0x100
TIMEOUT = 120  # seconds for one run of the tiny sequence, on a loaded machine


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


class Run:
    """One `abrade run` process whose stderr is collected as it comes."""

    kills = 0  # SIGKILLs sent by all runs

    def __init__(self, abrade, input_file, out, resume):
        args = [abrade, "run", input_file, "--out", out] + (["--resume"] if resume else [])
        self.process = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
        self.lines = []
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.process.stderr:
            self.lines.append(line)

    def text(self):
        return "".join(self.lines)

    def kill_when(self, condition, what):
        """SIGKILL as soon as condition() holds (polled every 5 ms)."""
        deadline = time.monotonic() + TIMEOUT
        while not condition():
            if self.process.poll() is not None:
                fail(f"the run ended (code {self.process.returncode}) before {what}:\n"
                     + self.text())
            if time.monotonic() > deadline:
                self.process.kill()
                fail(f"timed out waiting for {what}")
            time.sleep(0.005)
        self.kill(what)

    def kill_on_event(self, folder, prefix, mask, what):
        """SIGKILL on the first inotify event of `mask` (IN_CREATE, IN_MODIFY) for a file
        named prefix* in folder: no polling delay, so the kill lands inside the write."""
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        fd = libc.inotify_init1(os.O_NONBLOCK)
        if fd < 0 or libc.inotify_add_watch(fd, folder.encode(), mask) < 0:
            fail(f"inotify on {folder}: errno {ctypes.get_errno()}")
        deadline = time.monotonic() + TIMEOUT
        try:
            while True:
                if self.process.poll() is not None:
                    fail(f"the run ended before {what}:\n" + self.text())
                if time.monotonic() > deadline:
                    self.process.kill()
                    fail(f"timed out waiting for {what}")
                ready, _, _ = select.select([fd], [], [], 0.05)
                if not ready:
                    continue
                data = os.read(fd, 65536)
                offset = 0
                while offset < len(data):
                    length = int.from_bytes(data[offset + 12:offset + 16], "little")
                    name = data[offset + 16:offset + 16 + length].rstrip(b"\0").decode()
                    offset += 16 + length
                    if name.startswith(prefix):
                        self.kill(what)
                        return name
        finally:
            os.close(fd)

    def kill(self, what):
        os.kill(self.process.pid, signal.SIGKILL)
        Run.kills += 1
        self.process.wait()
        self.reader.join()
        print(f"killed {what}")

    def finish(self, what):
        try:
            self.process.wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            self.process.kill()
            fail(f"{what} timed out")
        self.reader.join()
        if self.process.returncode != 0:
            fail(f"{what} failed ({self.process.returncode}):\n" + self.text())
        return self.text()


def results(out):
    """Every checkpoint and series of a finished run, by relative path."""
    files = {}
    for root, _, names in os.walk(out):
        for name in names:
            if name.endswith(".ckpt") or name == "series.csv":
                path = os.path.join(root, name)
                with open(path, "rb") as f:
                    files[os.path.relpath(path, out)] = f.read()
    return files


def main():
    abrade, input_file, out = sys.argv[1:4]
    reference_out, out = os.path.join(out, "reference"), os.path.join(out, "killed")
    shutil.rmtree(reference_out, ignore_errors=True)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)

    started = time.monotonic()
    Run(abrade, input_file, reference_out, False).finish("the uninterrupted run")
    reference = results(reference_out)
    print(f"uninterrupted run: {time.monotonic() - started:.1f} s, {len(reference)} files")
    for name in ("sample/sample.ckpt", "iso5.ckpt", "iso10.ckpt", "shear5/series.csv",
                 "shear10/series.csv"):
        if name not in reference:
            fail(f"the uninterrupted run wrote no {name}")

    def exists(name):
        return lambda: os.path.exists(os.path.join(out, name))

    def after_write_kill(name, temporary):
        """The checkpoint is absent, or complete if the write beat the kill. A complete one is
        removed with everything the run wrote after it, as if the kill had landed just before
        the rename, so that the next runs take the same path whichever came first (they make
        the stage again, byte for byte)."""
        final = os.path.join(out, name)
        if os.path.exists(final):
            with open(final, "rb") as f:
                if f.read() != reference[name]:
                    fail(f"{name} exists after the kill but is not the complete checkpoint")
            written = os.stat(final).st_mtime_ns
            later = [os.path.join(folder, f) for folder, _, files in os.walk(out) for f in files
                     if os.stat(os.path.join(folder, f)).st_mtime_ns >= written]
            for path in later:
                os.remove(path)
            print(f"note: the write of {name} completed before the kill landed; removed it "
                  f"and the {len(later) - 1} file(s) written after it")
            return
        left = os.path.join(out, temporary)
        size = os.path.getsize(left) if os.path.exists(left) else 0
        print(f"{name} absent; the kill left {temporary} ({size} of {len(reference[name])} "
              "bytes), which --resume does not take")

    def resumed(run, stages, fresh):
        """The run took the checkpoints of `stages` and made `fresh` again (a series resumes
        from its last stage checkpoint: "[sample] resumed from", "[k0/iso10] resumed from")."""
        # A preparation continued from its own checkpoint still makes the sample.
        lines = [line for line in run.text().splitlines() if "preparation.ckpt" not in line]
        for stage in stages:
            if not any(f"{stage}] resumed from" in line for line in lines):
                fail(f"the run did not resume from {stage}'s checkpoint:\n" + run.text())
        for stage in fresh:
            if any(f"{stage}] resumed from" in line for line in lines):
                fail(f"the run resumed {stage}, which the kill had stopped:\n" + run.text())

    # 1. While the sample is being made (its clumps are in the cell and stepping).
    run = Run(abrade, input_file, out, False)
    run.kill_when(lambda: "spheres, time step" in run.text(), "during sample preparation")
    if os.path.exists(os.path.join(out, "sample", "sample.ckpt")):
        fail("sample.ckpt exists after a kill during sample preparation")
    # 1b. Resumed, and killed again once the preparation has written its own checkpoint: the
    # next run continues the preparation from there.
    run = Run(abrade, input_file, out, True)
    run.kill_when(exists("sample/preparation.ckpt"), "during sample preparation, after its checkpoint")
    # 2. During the first isotropic stage.
    run = Run(abrade, input_file, out, True)
    run.kill_when(exists("sample/sample.ckpt"), "during stage iso5")
    resumed(run, [], ["sample"])
    if "preparation.ckpt (step" not in run.text():
        fail("the sample preparation did not continue from its checkpoint:\n" + run.text())
    # 2b. During the first isotropic stage, once it has written a checkpoint of its own.
    run = Run(abrade, input_file, out, True)
    run.kill_when(exists("iso5.running.ckpt"), "during stage iso5, after its checkpoint")
    # 3. Inside the write of iso5.ckpt, the stage continued from its own checkpoint.
    run = Run(abrade, input_file, out, True)
    temporary = run.kill_on_event(out, "iso5.ckpt.tmp", IN_CREATE,
                                  "on the creation of iso5.ckpt's temporary")
    resumed(run, ["sample"], [])
    if "iso5] continued from" not in run.text():
        fail("iso5 did not continue from its own checkpoint:\n" + run.text())
    after_write_kill("iso5.ckpt", temporary)
    # 4. During the second isotropic stage.
    run = Run(abrade, input_file, out, True)
    run.kill_when(exists("iso5.ckpt"), "during stage iso10")
    resumed(run, ["sample"], ["iso5"])
    # 5. Inside the write of iso10.ckpt, its bytes in the temporary, before the rename.
    run = Run(abrade, input_file, out, True)
    temporary = run.kill_on_event(out, "iso10.ckpt.tmp", IN_MODIFY,
                                  "on the first write into iso10.ckpt's temporary")
    resumed(run, ["iso5"], [])
    after_write_kill("iso10.ckpt", temporary)
    # 6. During the first shear test (its series half written).
    run = Run(abrade, input_file, out, True)
    run.kill_when(exists("shear5/series.csv.partial"), "during shear test shear5")
    resumed(run, ["iso5"], ["iso10"])
    # 7. During the second shear test, once it has written a checkpoint of its own.
    run = Run(abrade, input_file, out, True)
    run.kill_when(exists("shear10/test.ckpt"), "during shear test shear10, after its checkpoint")
    resumed(run, ["iso10"], [])
    if not os.path.exists(os.path.join(out, "shear10", "series.csv.partial")) and \
            os.path.exists(os.path.join(out, "shear10", "series.csv")):
        fail("shear10/series.csv is complete after a kill during shear10")
    # Then to the end: only shear10 is left to run.
    last = Run(abrade, input_file, out, True)
    last.finish("the last resumed run")
    resumed(last, ["iso10"], [])
    if "shear10: resumed from" not in last.text() or "test.ckpt" not in last.text():
        fail("shear10 did not continue from its own checkpoint:\n" + last.text())

    resumed = results(out)
    if sorted(resumed) != sorted(reference):
        fail(f"files differ: {sorted(resumed)} against {sorted(reference)}")
    for name, content in reference.items():
        if resumed[name] != content:
            fail(f"{name} differs from the uninterrupted run's")
    print(f"all {len(reference)} files the same byte for byte after {Run.kills} kills; "
          f"{time.monotonic() - started:.1f} s in all")


if __name__ == "__main__":
    main()
