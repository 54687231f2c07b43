"""What a number was measured on: the record every run keeps beside its results (issue 9)."""
from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path


def utc_now() -> str:
    """The current UTC time as the run records write it (ISO 8601, seconds, 'Z')."""
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo (Linux), else platform.processor()."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine_info() -> dict:
    """The machine record. The CPU's vector ISA is part of it: oneDNN picks its convolution kernels by ISA (AVX2
    against AVX-512 changes a 1500-step BC's loss in the second digit and its success on 20 scenes), so the same
    seed gives the same numbers only where `DNNL_MAX_CPU_ISA` or the CPU match (simlauncher.nn.encoder)."""
    import torch

    return {"platform": platform.platform(), "python": sys.version.split()[0], "cpu_count": os.cpu_count(),
            "cpu": cpu_model(), "torch_cpu_capability": torch.backends.cpu.get_cpu_capability(),
            "dnnl_max_cpu_isa": os.environ.get("DNNL_MAX_CPU_ISA", "unset"),
            "torch": torch.__version__, "torch_threads": torch.get_num_threads(), "hostname": platform.node()}
