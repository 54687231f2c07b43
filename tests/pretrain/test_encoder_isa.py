"""The conv encoder runs with the same oneDNN kernels on every x86-64 host, so a seed's numbers travel."""
import os
import subprocess
import sys

import pytest

from simlauncher.nn.encoder import IS_X86_64

x86_only = pytest.mark.skipif(not IS_X86_64, reason="x86-64 ISA pin")


def _python(code: str, isa: str | None) -> str:
    """Run ``code`` in a fresh interpreter with DNNL_MAX_CPU_ISA set to ``isa`` (None: unset); its stdout."""
    env = {k: v for k, v in os.environ.items() if k != "DNNL_MAX_CPU_ISA"}
    if isa is not None:
        env["DNNL_MAX_CPU_ISA"] = isa
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          check=True).stdout.strip()


_ISA_AFTER_IMPORT = "import os, simlauncher.nn.encoder; print(os.environ.get('DNNL_MAX_CPU_ISA', 'unset'))"


@x86_only
def test_importing_the_encoder_pins_onednn_to_avx2():
    assert _python(_ISA_AFTER_IMPORT, None) == "AVX2"


@x86_only
def test_a_users_own_isa_setting_wins():
    assert _python(_ISA_AFTER_IMPORT, "AVX512_CORE") == "AVX512_CORE"


@x86_only
def test_encoder_gradients_are_the_same_as_with_avx2_whatever_the_host_has():
    # On an AVX-512 host, without the pin, the gradient sums differ in the sixth significant digit (an AMD EPYC:
    # -25815.0999 against -25815.1008); on an AVX2 host they match anyway.
    code = ("import torch; from simlauncher.nn.encoder import EncoderConfig, ImageEncoder; torch.manual_seed(0); "
            "enc = ImageEncoder(EncoderConfig(num_cameras=1, input_size=64, feature_dim=16)); "
            "x = torch.randint(0, 256, (32, 1, 64, 64, 3), dtype=torch.uint8); enc(x).pow(2).sum().backward(); "
            "print(repr(sum(p.grad.double().sum().item() for p in enc.parameters())))")
    outputs = {_python(code, isa) for isa in (None, "AVX2")}
    assert len(outputs) == 1, outputs
