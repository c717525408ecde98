import numpy as np
import pytest

from sciscope.core.matcap import MATCAP_NAMES, render_matcap

BLENDABLE = [name for name in MATCAP_NAMES if name != "normal"]
SIZE = 64


def _blend(images: np.ndarray, color) -> np.ndarray:
    r, g, b = color
    return r * images[0] + g * images[1] + b * images[2] + (1.0 - r - g - b) * images[3]


def _srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _pixel_of(size: int, x: float, y: float) -> tuple[int, int]:
    """Row and column whose normal is closest to view-space (x, y)."""
    col = int(round((x + 1.0) / 2.0 * size - 0.5))
    row = int(round((1.0 - y) / 2.0 * size - 0.5))
    return row, col


def test_names_match_the_material_list():
    assert set(MATCAP_NAMES) == {
        "clay", "wax", "candy", "flat", "mud", "ceramic", "jade", "normal"
    }  # fmt: skip


@pytest.mark.parametrize("name", MATCAP_NAMES)
def test_shape_dtype_range(name):
    images = render_matcap(name, SIZE)
    assert images.shape == (4, SIZE, SIZE, 3)
    assert images.dtype == np.float32
    assert np.isfinite(images).all()
    assert images.min() >= 0.0
    assert images.max() <= 1.0


def test_default_size():
    assert render_matcap("clay").shape == (4, 256, 256, 3)


@pytest.mark.parametrize("size", [8, 9, 255, 2048])
def test_sizes_accepted(size):
    assert render_matcap("wax", size).shape == (4, size, size, 3)


def test_numpy_integer_size_accepted():
    assert render_matcap("mud", np.int64(16)).shape == (4, 16, 16, 3)


@pytest.mark.parametrize("name", MATCAP_NAMES)
def test_deterministic(name):
    np.testing.assert_array_equal(render_matcap(name, 32), render_matcap(name, 32))


@pytest.mark.parametrize(
    "color", [(0.9, 0.5, 0.2), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (0.3, 0.6, 0.1)]
)
def test_flat_reproduces_base_color(color):
    images = render_matcap("flat", SIZE)
    out = _blend(images, color)
    np.testing.assert_allclose(out, np.broadcast_to(color, out.shape), atol=1e-6)


def test_flat_images_are_unit_channels():
    images = render_matcap("flat", 16)
    for c in range(3):
        expected = np.zeros(3)
        expected[c] = 1.0
        assert (images[c] == expected).all()
    assert (images[3] == 0.0).all()


def test_normal_is_static():
    images = render_matcap("normal", SIZE)
    for i in range(1, 4):
        np.testing.assert_array_equal(images[i], images[0])
    # Whatever the base color, the blend gives the image back.
    np.testing.assert_allclose(_blend(images, (0.9, 0.1, 0.3)), images[0], atol=1e-6)


def test_normal_center_and_top():
    size = 255  # odd: the middle pixel faces the camera exactly
    images = render_matcap("normal", size)
    center = images[0, size // 2, size // 2]
    np.testing.assert_allclose(center, _srgb_to_linear([0.5, 0.5, 1.0]), atol=1e-3)
    top = images[0, 0, size // 2]
    assert top[1] > top[0] and top[1] > top[2]
    right = images[0, size // 2, size - 1]
    assert right[0] > right[1] and right[0] > right[2]


def test_normal_outside_disk_uses_rim():
    images = render_matcap("normal", SIZE)
    # Corner pixels are outside the disk: normal on the rim (z = 0 -> blue 0.5 in sRGB).
    corner = images[0, 0, 0]
    np.testing.assert_allclose(corner[2], _srgb_to_linear(0.5), atol=1e-6)
    # Top-left corner points up-left: more green than red.
    assert corner[1] > corner[0]


def test_clay_mid_gray_center_is_mid_light():
    size = 255
    images = render_matcap("clay", size)
    center = _blend(images, (0.5, 0.5, 0.5))[size // 2, size // 2]
    assert ((center >= 0.25) & (center <= 0.7)).all(), center


@pytest.mark.parametrize("name", ["clay", "wax", "candy", "mud", "ceramic", "jade"])
def test_lit_side_brighter_than_far_side(name):
    size = 128
    images = render_matcap(name, size)
    out = _blend(images, (0.6, 0.6, 0.6)).mean(axis=-1)
    # Key light comes from the upper left; compare against the lower right.
    lit = out[_pixel_of(size, -0.45, 0.45)]
    far = out[_pixel_of(size, 0.45, -0.45)]
    assert lit > far + 0.05, (lit, far)


@pytest.mark.parametrize("name", BLENDABLE)
def test_channel_images_are_color_separated(name):
    images = render_matcap(name, SIZE)
    r, g, b, k = images
    # Away from its own channel, each image holds only the color-independent light (K).
    np.testing.assert_allclose(r[..., 1:], k[..., 1:], atol=1e-6)
    np.testing.assert_allclose(g[..., [0, 2]], k[..., [0, 2]], atol=1e-6)
    np.testing.assert_allclose(b[..., :2], k[..., :2], atol=1e-6)
    assert (r[..., 0] >= r[..., 1]).all()
    assert (r[..., 0] >= r[..., 2]).all()
    assert (g[..., 1] >= g[..., 0]).all()
    assert (b[..., 2] >= b[..., 0]).all()


@pytest.mark.parametrize("name", ["clay", "wax", "candy", "mud", "ceramic", "jade"])
def test_black_surface_is_darker_than_white(name):
    images = render_matcap(name, SIZE)
    white = _blend(images, (1.0, 1.0, 1.0))
    black = images[3]
    assert black.mean() < 0.5 * white.mean()


def test_materials_differ():
    stacks = {name: render_matcap(name, 32) for name in MATCAP_NAMES}
    names = list(stacks)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert np.abs(stacks[a] - stacks[b]).max() > 0.02, (a, b)


def test_candy_is_glossier_than_clay_and_mud():
    k = {name: render_matcap(name, SIZE)[3].max() for name in ("clay", "mud", "candy")}
    assert k["candy"] > 0.8
    assert k["clay"] < 0.15
    assert k["mud"] < 0.05


def test_mud_is_darker_than_clay():
    gray = (0.5, 0.5, 0.5)
    mud = _blend(render_matcap("mud", SIZE), gray).mean()
    clay = _blend(render_matcap("clay", SIZE), gray).mean()
    assert mud < clay


def test_jade_shadows_lean_green():
    images = render_matcap("jade", 128)
    out = _blend(images, (0.5, 0.5, 0.5))
    shadow = out[_pixel_of(128, 0.6, -0.6)]
    assert shadow[1] > shadow[0]


@pytest.mark.parametrize("name", MATCAP_NAMES)
def test_outside_disk_repeats_the_rim(name):
    size = 128
    images = render_matcap(name, size)
    # Corner pixels on the diagonal lie outside the disk, all along the same direction, so
    # they share the rim normal at 45 degrees.
    corner = images[:, 0, 0]
    for i in (1, 2, 3):
        np.testing.assert_allclose(images[:, i, i], corner, atol=1e-6)
    # Each corner differs from the others (the direction matters, not just being outside).
    assert np.abs(images[:, 0, -1] - images[:, -1, 0]).max() > 0.01 or name == "flat"


@pytest.mark.parametrize("name", ["", "Clay", "metal", None, 3])
def test_bad_name(name):
    with pytest.raises(ValueError, match="'name'") as info:
        render_matcap(name)
    for valid in MATCAP_NAMES:
        assert valid in str(info.value)


@pytest.mark.parametrize("size", [0, 7, 2049, -5])
def test_size_out_of_range(size):
    with pytest.raises(ValueError, match="'size'"):
        render_matcap("clay", size)


@pytest.mark.parametrize("size", [64.0, "64", True, None])
def test_size_wrong_type(size):
    with pytest.raises(TypeError, match="'size'"):
        render_matcap("clay", size)
