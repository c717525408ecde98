"""sciscope: a viewer for 3D geometry data and the quantities on it.

The module-level functions follow polyscope's Python API, so ``import sciscope as ps``
runs polyscope scripts.
"""

from __future__ import annotations

from . import quantities as _quantities
from ._appearance import (
    get_background_color,
    get_exposure,
    get_gamma,
    get_ground_plane_height,
    get_ground_plane_mode,
    get_render_scene,
    get_shadow_blur_iters,
    get_shadow_darkness,
    get_SSAA_factor,
    get_SSAO_enabled,
    get_SSAO_radius,
    get_SSAO_sample_count,
    get_SSAO_strength,
    get_transparency_mode,
    get_transparency_render_passes,
    get_white_level,
    set_background_color,
    set_exposure,
    set_gamma,
    set_ground_plane_height,
    set_ground_plane_height_factor,
    set_ground_plane_height_mode,
    set_ground_plane_mode,
    set_render_scene,
    set_shadow_blur_iters,
    set_shadow_darkness,
    set_SSAA_factor,
    set_SSAO_enabled,
    set_SSAO_radius,
    set_SSAO_sample_count,
    set_SSAO_strength,
    set_transparency_mode,
    set_transparency_render_passes,
    set_white_level,
)
from ._camera_views import (
    add_color_alpha_image_quantity,
    add_color_image_quantity,
    add_color_render_image_quantity,
    add_depth_render_image_quantity,
    add_raw_color_alpha_render_image_quantity,
    add_raw_color_render_image_quantity,
    add_scalar_image_quantity,
    add_scalar_render_image_quantity,
    get_camera_view,
    get_floating_quantity,
    get_quantity_buffer,
    get_view_camera_parameters,
    has_camera_view,
    has_floating_quantity,
    register_camera_view,
    remove_all_floating_quantities,
    remove_camera_view,
    remove_floating_quantity,
    set_view_camera_parameters,
)
from ._errors import (
    error,
    get_errors_throw_exceptions,
    set_errors_throw_exceptions,
    terminating_error,
)
from ._errors import wrap_public as _wrap_public
from ._gaussian_particles import (
    get_gaussian_particles,
    has_gaussian_particles,
    register_gaussian_particles,
    remove_gaussian_particles,
)
from ._gizmos import (
    add_transformation_gizmo,
    get_all_transformation_gizmos,
    get_transformation_gizmo,
    remove_all_transformation_gizmos,
    remove_transformation_gizmo,
)
from ._gpu import GPUError, GPUOutOfMemoryError, render_device_info
from ._groups import create_group, get_group, has_group, remove_all_groups, remove_group
from ._implicit import (
    render_implicit_surface,
    render_implicit_surface_color,
    render_implicit_surface_raw_color,
    render_implicit_surface_scalar,
)
from ._logging import info, set_print_prefix, set_verbosity, set_warn_for_invalid_values, warning
from ._output import (
    get_render_engine_backend_name,
    init,
    is_headless,
    is_initialized,
    screenshot,
    screenshot_to_buffer,
    set_allow_headless_backends,
    set_egl_device_index,
    set_enable_render_error_checks,
    set_screenshot_extension,
    set_use_prefs_file,
    shutdown,
)
from ._picking import pick, screen_coords_to_world_position
from ._registration import (
    get_all_structures,
    get_curve_network,
    get_point_cloud,
    get_sparse_volume_grid,
    get_surface_mesh,
    get_volume_grid,
    get_volume_mesh,
    has_curve_network,
    has_point_cloud,
    has_sparse_volume_grid,
    has_surface_mesh,
    has_volume_grid,
    has_volume_mesh,
    register_curve_network,
    register_point_cloud,
    register_sparse_volume_grid,
    register_surface_mesh,
    register_volume_grid,
    register_volume_mesh,
    remove_all_structures,
    remove_curve_network,
    remove_everything,
    remove_point_cloud,
    remove_sparse_volume_grid,
    remove_surface_mesh,
    remove_volume_grid,
    remove_volume_mesh,
    set_autocenter_structures,
    set_autoscale_structures,
)
from ._selection import get_selection, have_selection, reset_selection
from ._slice_planes import (
    add_scene_slice_plane,
    add_slice_plane,
    get_all_slice_planes,
    get_slice_plane,
    remove_all_slice_planes,
    remove_last_scene_slice_plane,
    remove_slice_plane,
)
from ._view import (
    get_aspect_ratio_width_over_height,
    get_bounding_box,
    get_buffer_size,
    get_camera_view_matrix,
    get_front_dir,
    get_length_scale,
    get_up_dir,
    get_vertical_fov_degrees,
    get_view_as_json,
    get_view_buffer_resolution,
    get_view_camera_position,
    get_view_center,
    get_view_projection_mode,
    get_window_size,
    look_at,
    look_at_dir,
    reset_camera_to_home_view,
    screen_coords_to_world_ray,
    set_automatically_compute_scene_extents,
    set_bounding_box,
    set_camera_view_matrix,
    set_front_dir,
    set_length_scale,
    set_up_dir,
    set_vertical_fov_degrees,
    set_view_as_json,
    set_view_center,
    set_view_center_and_look_at,
    set_view_center_and_project,
    set_view_center_raw,
    set_view_from_json,
    set_view_projection_mode,
    set_window_size,
    update_scene_extents,
)
from .adapters import register, to_pyvista, to_trimesh
from .app.window import (
    clear_files_dropped_callback,
    clear_user_callback,
    frame_tick,
    set_files_dropped_callback,
    set_user_callback,
    show,
    unshow,
    window_requests_close,
)
from .app.window_options import (
    get_always_redraw,
    get_enable_vsync,
    get_frame_tick_limit_fps_mode,
    get_max_fps,
    get_redraw_requested,
    get_window_resizable,
    request_redraw,
    set_always_redraw,
    set_do_default_mouse_interaction,
    set_enable_vsync,
    set_frame_tick_limit_fps_mode,
    set_give_focus_on_show,
    set_hide_window_after_show,
    set_invoke_user_callback_for_nested_show,
    set_max_fps,
    set_program_name,
    set_window_resizable,
)
from .core.camera_parameters import CameraExtrinsics, CameraIntrinsics, CameraParameters
from .core.colormaps import known_colormaps, load_color_map
from .core.groups import Group
from .core.materials import load_blendable_material, load_static_material
from .core.navigation import get_navigation_style, set_navigation_style
from .core.pick import PickResult
from .core.slice_plane import SlicePlane
from .core.transformation_gizmo import TransformationGizmo
from .structures import (
    CameraView,
    CurveNetwork,
    PointCloud,
    SurfaceMesh,
    VolumeGrid,
    VolumeMesh,
)
from .structures.gaussian_particles import GaussianParticles
from .structures.sparse_volume_grid import SparseVolumeGrid
from .ui import (
    build_pick_gui,
    build_polyscope_gui,
    build_structure_gui,
    build_user_gui_and_invoke_callback,
    clear_configure_imgui_style_callback,
    clear_prepare_imgui_fonts_callback,
    get_build_gui,
    get_key_code,
    get_right_gui_pane_width,
    get_ui_scale,
    set_build_default_gui_panels,
    set_build_gui,
    set_configure_imgui_style_callback,
    set_display_message_popups,
    set_open_imgui_window_for_user_callback,
    set_prepare_imgui_fonts_callback,
    set_right_gui_pane_width,
    set_ui_scale,
    set_user_gui_is_on_right_side,
)

__version__ = "0.1.0"

# set_errors_throw_exceptions(False) applies to every public entry: wrapped here, once.
_wrap_public(globals(), (PointCloud, SurfaceMesh, CurveNetwork, VolumeMesh, CameraView,
                         VolumeGrid, SparseVolumeGrid, GaussianParticles,
                         *(getattr(_quantities, n) for n in _quantities.__all__)))

_LAZY_MODULES = ("imgui", "implot")


def __getattr__(name: str):
    """``sciscope.imgui`` / ``sciscope.implot``: imgui-bundle's modules, imported on first use
    (through the submodules of the same names, so ``import sciscope.imgui`` gives the same)."""
    if name in _LAZY_MODULES:
        import importlib

        module = importlib.import_module(f"{__name__}.{name}")
        globals()[name] = module
        return module
    raise AttributeError(f"module 'sciscope' has no attribute {name!r}")
