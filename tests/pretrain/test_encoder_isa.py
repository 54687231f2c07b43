"""The conv encoder runs with the same oneDNN kernels on every x86-64 host, so a seed's numbers travel."""
import os
import platform
import subprocess
import sys

import pytest

x86_only = pytest.mark.skipif(platform.machine().lower() not in ("x86_64", "amd64"), reason="x86-64 ISA pin")


def _isa_after_import(env_isa: str | None) -> str:
    env = {k: v for k, v in os.environ.items() if k != "DNNL_MAX_CPU_ISA"}
    if env_isa is not None:
        env["DNNL_MAX_CPU_ISA"] = env_isa
    code = "import os, simlauncher.nn.encoder; print(os.environ.get('DNNL_MAX_CPU_ISA', 'unset'))"
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          check=True).stdout.strip()


@x86_only
def test_importing_the_encoder_pins_onednn_to_avx2():
    assert _isa_after_import(None) == "AVX2"


@x86_only
def test_a_users_own_isa_setting_wins():
    assert _isa_after_import("AVX512_CORE") == "AVX512_CORE"


@x86_only
def test_encoder_gradients_are_the_same_as_with_avx2_whatever_the_host_has():
    # On an AVX-512 host, without the pin, the gradient sums differ in the sixth significant digit (an AMD EPYC:
    # -25815.0999 against -25815.1008); on an AVX2 host they match anyway.
    code = ("import torch; from simlauncher.nn.encoder import EncoderConfig, ImageEncoder; torch.manual_seed(0); "
            "enc = ImageEncoder(EncoderConfig(num_cameras=1, input_size=64, feature_dim=16)); "
            "x = torch.randint(0, 256, (32, 1, 64, 64, 3), dtype=torch.uint8); enc(x).pow(2).sum().backward(); "
            "print(repr(sum(p.grad.double().sum().item() for p in enc.parameters())))")
    outputs = set()
    for isa in (None, "AVX2"):
        env = {k: v for k, v in os.environ.items() if k != "DNNL_MAX_CPU_ISA"}
        if isa:
            env["DNNL_MAX_CPU_ISA"] = isa
        outputs.add(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                   check=True).stdout.strip())
    assert len(outputs) == 1, outputs
