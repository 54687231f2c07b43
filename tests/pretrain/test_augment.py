import torch

from simlauncher.nn.augment import AugmentConfig, Augmenter, color_jitter, random_rotate, random_shift


def _batch():
    g = torch.Generator().manual_seed(0)
    x = torch.rand(4, 2, 3, 16, 16, generator=g)
    x[:, :, :, :4, :] = 0.0  # masked background rows
    return x


def test_shapes_and_ranges_kept():
    x = _batch()
    out = Augmenter(AugmentConfig(rotate_deg=5.0), seed=1)(x)
    assert out.shape == x.shape and out.dtype == torch.float32
    assert out.min() >= 0.0 and out.max() <= 1.0


def test_colour_jitter_keeps_masked_background_black():
    x = _batch()
    out = color_jitter(x, 0.5, 0.5, 0.5, keep_background=True, generator=torch.Generator().manual_seed(2))
    assert torch.all(out[:, :, :, :4, :] == 0)
    assert not torch.allclose(out[:, :, :, 4:, :], x[:, :, :, 4:, :])


def test_random_shift_is_a_translation():
    x = torch.zeros(1, 3, 16, 16)
    x[0, :, 8, 8] = 1.0
    out = random_shift(x, pad=3, generator=torch.Generator().manual_seed(3))
    assert out.sum() == 3.0  # the single bright pixel moved, not blurred
    r, c = torch.nonzero(out[0, 0])[0].tolist()
    assert abs(r - 8) <= 3 and abs(c - 8) <= 3


def test_random_rotation_turns_a_bar_about_the_centre():
    import math

    x = torch.zeros(1, 3, 33, 33)
    x[0, :, 16, 4:29] = 1.0  # horizontal bar through the centre
    assert random_rotate(x, 0.0) is x
    angle = (torch.rand(1, generator=torch.Generator().manual_seed(5)) * 2 - 1).item() * 30.0  # what it draws
    out = random_rotate(x, 30.0, generator=torch.Generator().manual_seed(5))
    assert out.shape == x.shape and out.min() >= 0.0 and out.max() <= 1.0
    assert out[0, 0, 16, 16] > 0.9  # the centre stays put
    col = 16 - 10  # 10 px left of the centre the bar is now |10 tan(angle)| rows off its row
    rows = torch.arange(33, dtype=torch.float32)
    centroid = (out[0, 0, :, col] * rows).sum() / out[0, 0, :, col].sum()
    assert abs(abs(centroid.item() - 16) - 10 * math.tan(math.radians(abs(angle)))) < 0.75
    assert abs(angle) > 5  # this seed turns it visibly
    assert abs(out.sum().item() - x.sum().item()) / x.sum().item() < 0.2  # brightness roughly conserved


def test_rejects_uint8_input():
    import pytest

    with pytest.raises(ValueError, match="float images"):
        random_shift(torch.zeros(1, 3, 8, 8, dtype=torch.uint8))


def test_pretrain_help_lists_every_stage_option(capsys):
    # The options' help comes from the config docstrings, which quote success rates ("90 %"): --help must print.
    import pytest

    from simlauncher.pretrain.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["bc", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "--augment-rotate-deg" in out and "90 %" in out
