"""Bone meshes into MJCF, and pictures of runs: still images, MP4s, the viewer's refusal without a display."""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import DEMO_OSIM, DEMO_OSIM_30000, MS41, RELEASE

from converters.errors import ParseError
from converters.meshes import read_vtp
from converters.mjcf import compile_spec, write_mjcf
from converters.mjcf.visuals import CAPSULE_GROUP, MESH_GROUP
from converters.osim import read_osim

# A square and a triangle over five points: the square fans into two triangles.
_VTP = """<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
 <PolyData><Piece NumberOfPoints="5" NumberOfPolys="2">
  <Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">
   0 0 0  0.1 0 0  0.1 0.2 0  0 0.2 0  0.05 0.1 0.3
  </DataArray></Points>
  <Polys>
   <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3  0 1 4</DataArray>
   <DataArray type="Int32" Name="offsets" format="ascii">4 7</DataArray>
  </Polys>
 </Piece></PolyData>
</VTKFile>
"""
_MESH_4X = """<attached_geometry>
   <Mesh name="upper_arm_bone"><socket_frame>..</socket_frame><scale_factors>1 2 0.5</scale_factors>
     <mesh_file>bone.vtp</mesh_file></Mesh>
 </attached_geometry>
 <components>
  <PhysicalOffsetFrame name="marker_frame"><socket_parent>..</socket_parent>
   <translation>0.01 -0.1 0.02</translation><orientation>0.3 -0.2 0.5</orientation>
   <attached_geometry><Mesh name="offset_bone"><socket_frame>..</socket_frame><mesh_file>bone.vtp</mesh_file></Mesh>
   </attached_geometry>
  </PhysicalOffsetFrame>
 </components>"""
_MESH_30000 = """<Body name="upper_arm">
 <VisibleObject><GeometrySet><objects>
  <DisplayGeometry><geometry_file>bone.vtp</geometry_file><transform>0.3 -0.2 0.5 0.01 -0.1 0.02</transform>
   <scale_factors>1 2 0.5</scale_factors></DisplayGeometry>
 </objects></GeometrySet></VisibleObject>"""


def _write_vtp(folder):
    (folder / "bone.vtp").write_text(_VTP)
    return folder / "bone.vtp"


def test_a_vtp_is_read_and_its_polygons_fanned_into_triangles(tmp_path):
    surface = read_vtp(_write_vtp(tmp_path))
    assert surface.vertices.shape == (5, 3) and surface.vertices[2].tolist() == pytest.approx([0.1, 0.2, 0.0])
    assert surface.triangles.tolist() == [[0, 1, 2], [0, 2, 3], [0, 1, 4]]


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t.replace('format="ascii">0 1 2 3', 'format="binary">0 1 2 3'), "format 'binary' is not read"),
        (lambda t: t.replace("0 1 2 3  0 1 4", "0 1 2 3  0 1 9"), "names a point the file does not have"),
        (lambda t: t.replace('type="PolyData"', 'type="UnstructuredGrid"'), "not VTK PolyData"),
    ],
)
def test_a_bad_vtp_is_refused_naming_the_file(tmp_path, edit, message):
    path = tmp_path / "bad.vtp"
    path.write_text(edit(_VTP))
    with pytest.raises(ParseError, match=message) as error:
        read_vtp(path)
    assert str(path) in str(error.value)


def _world_vertices(model: mujoco.MjModel, data: mujoco.MjData, geom: str) -> np.ndarray:
    """A mesh geom's vertices in the world: MuJoCo recentres a mesh on its own frame, the geom's pose undoes it."""
    g = model.geom(geom)
    mesh = int(g.dataid[0])
    start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
    local = model.mesh_vert[start : start + count].astype(float)
    return local @ data.geom_xmat[g.id].reshape(3, 3).T + data.geom_xpos[g.id]


@pytest.mark.parametrize("layout", ["40000", "30000"])
def test_a_mesh_sits_on_its_body_frame_as_the_osim_places_it(tmp_path, layout):
    # Fixtures made by editing the demo arm: a scaled mesh on upper_arm (4.x also one on an offset frame;
    # 3.x the same offset as DisplayGeometry's transform). The writer's site of each OpenSim body frame is
    # checked against OpenSim elsewhere (test_writer_kinematics); here the mesh must sit on that frame.
    _write_vtp(tmp_path)
    if layout == "40000":
        text = DEMO_OSIM.read_text().replace(
            '<Body name="upper_arm">\n\t\t\t\t\t<attached_geometry />', f'<Body name="upper_arm">{_MESH_4X}', 1
        )
    else:
        text = DEMO_OSIM_30000.read_text().replace('<Body name="upper_arm">', _MESH_30000, 1)
    osim = tmp_path / "arm_with_bone.osim"
    osim.write_text(text)
    model = read_osim(osim)
    assert len(model.meshes) == (2 if layout == "40000" else 1)
    files = {"bone.vtp": _stl_of(tmp_path)}
    compiled = compile_spec(write_mjcf(model, mesh_files=files).spec)
    data = mujoco.MjData(compiled)
    data.qpos[:] = np.random.default_rng(3).uniform(-0.5, 0.5, compiled.nq)
    mujoco.mj_kinematics(compiled, data)
    site = compiled.site("upper_arm").id
    frame_rotation, frame_origin = data.site_xmat[site].reshape(3, 3), data.site_xpos[site]
    source = read_vtp(tmp_path / "bone.vtp").vertices
    cases = {f"visual:upper_arm:{k}": mesh for k, mesh in enumerate(model.meshes)}
    for geom, mesh in cases.items():
        expected = (source * mesh.scale) @ mesh.frame.rotation.T + mesh.frame.translation_m
        expected = expected @ frame_rotation.T + frame_origin
        got = _world_vertices(compiled, data, geom)
        # the same points in any order: MuJoCo keeps the file's vertex order; float32 STL and mesh_vert
        # carry 7 digits of 0.3 m
        assert np.abs(np.sort(got, axis=0) - np.sort(expected, axis=0)).max() < 1e-6
    assert compiled.geom_group[compiled.geom("visual:upper_arm:0").id] == MESH_GROUP
    capsules = [compiled.geom(g).name for g in range(compiled.ngeom) if compiled.geom_group[g] == CAPSULE_GROUP]
    assert capsules and not any(name.startswith("visual:upper_arm:capsule") for name in capsules)
    assert compiled.geom_contype[compiled.geom("visual:upper_arm:0").id] == 0


def _stl_of(folder):
    from converters.meshes import mujoco_mesh_file

    return mujoco_mesh_file(folder / "bone.vtp", folder / "cache")


def test_meshes_change_no_mass_and_a_missing_file_is_reported_with_capsules_kept():
    model = read_osim(DEMO_OSIM)
    plain = compile_spec(write_mjcf(model).spec)
    assert plain.nmesh == 0 and (plain.geom_group == CAPSULE_GROUP).sum() >= len(model.bodies)
    from dataclasses import replace

    from converters.model import Frame, Mesh

    with_bone = replace(model, meshes=(Mesh("humerus.vtp", Frame("upper_arm")),))
    conversion = write_mjcf(with_bone, mesh_files={})
    assert ("bone mesh (file not found; the body is drawn as capsules)", "humerus.vtp", "") in conversion.omitted
    compiled = compile_spec(conversion.spec)
    assert np.array_equal(compiled.body_mass, plain.body_mass)
    assert np.array_equal(compiled.body_inertia, plain.body_inertia)


@pytest.mark.requires_release
def test_every_release_bone_is_found_and_converted(tmp_path):
    if not MS41.is_dir():
        pytest.skip(f"no MoBL-ARMS release at {RELEASE}")
    from upexdyn_mj.pictures.scene import mesh_files

    for osim in (
        MS41 / "MOBL_ARMS_module6_7_CMC.osim",
        RELEASE
        / "Benchmarking Simulations"
        / "3.3 Model with Millard-Schutte Matched Curves"
        / "MOBL_ARMS_module6_7_CMC.osim",
    ):
        model = read_osim(osim)
        files = mesh_files(model, tmp_path)
        assert len(model.meshes) == 33 and set(files) == {m.file for m in model.meshes}
        compiled = compile_spec(write_mjcf(model, mesh_files=files).spec)
        assert compiled.nmesh == 33


def test_a_run_writes_its_start_and_end_pictures_and_a_video(tmp_path):
    import imageio_ffmpeg
    import matplotlib.image

    from upexdyn_mj.cli import main

    out = tmp_path / "runs"
    assert (
        main(
            [
                "gravity",
                "--joint",
                "elbow",
                "--model",
                "demo",
                "--duration",
                "1",
                "--out",
                str(out),
                "--pictures",
                "--video",
            ]
        )
        == 0
    )
    folder = out / "module1_elbow_demo"
    start, end = (matplotlib.image.imread(folder / name)[..., :3] for name in ("start.png", "end.png"))
    assert start.shape == (480, 480, 3)
    # the arm is drawn (not a blank frame) and has moved between the two (the elbow falls ~10 deg in 1 s)
    assert (start.max(axis=2) > 0.2).mean() > 0.005
    assert np.abs(start - end).max() > 0.2
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(folder / "run.mp4"))
    assert frames == 31 and seconds == pytest.approx(31 / 30, abs=0.05)  # 30 frames per simulated second
    assert (
        main(["gravity", "--joint", "elbow", "--model", "demo", "--duration", "1", "--out", str(out), "--video"]) == 2
    )  # kept unless --overwrite


def test_view_without_a_display_says_so(monkeypatch, capsys):
    from upexdyn_mj.cli import main

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "demo"]) == 2
    assert "no display" in capsys.readouterr().err


def test_headless_rendering_is_chosen_before_mujoco_is_imported():
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    code = "import upexdyn_mj, os, mujoco; print(os.environ.get('MUJOCO_GL'))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert result.stdout.strip() == "egl"


def test_a_bone_in_a_format_nothing_reads_is_drawn_as_capsules_and_says_why(tmp_path):
    from dataclasses import replace

    from converters.model import Frame, Mesh
    from upexdyn_mj.pictures.bone_meshes import add_found_meshes

    (tmp_path / "humerus.asc").write_text("NORM_ASCII\n")  # SIMM's own polyhedron format
    model = replace(read_osim(DEMO_OSIM), meshes=(Mesh("humerus.asc", Frame("upper_arm")),), mesh_dirs=(str(tmp_path),))
    spec = write_mjcf(model).spec
    found, missing = add_found_meshes(spec, model, cache=tmp_path / "cache")
    assert found == 0 and len(missing) == 1
    kind, name, _ = missing[0]
    assert name == "humerus.asc" and "'.asc' is neither VTK PolyData" in kind and "capsules" in kind
    assert compile_spec(spec).nmesh == 0


def test_a_conversion_with_a_relative_cache_loads_from_another_folder(tmp_path, monkeypatch):
    """Mesh files are named by absolute paths: MuJoCo resolves relative ones against the MJCF's folder."""
    from converters.meshes import mujoco_mesh_file
    from converters.mjcf.save import save_mjcf

    _write_vtp(tmp_path)
    monkeypatch.chdir(tmp_path)
    stl = mujoco_mesh_file(Path("bone.vtp"), Path("cache"))
    assert stl.is_absolute()
    text = DEMO_OSIM.read_text().replace(
        '<Body name="upper_arm">\n\t\t\t\t\t<attached_geometry />', f'<Body name="upper_arm">{_MESH_4X}', 1
    )
    (tmp_path / "arm.osim").write_text(text)
    spec = write_mjcf(read_osim(tmp_path / "arm.osim"), mesh_files={"bone.vtp": stl}).spec
    (tmp_path / "elsewhere").mkdir()
    saved = save_mjcf(spec, tmp_path / "elsewhere" / "arm.xml")
    assert mujoco.MjModel.from_xml_path(str(saved)).nmesh == 2  # the scaled bone and the offset one


def test_a_geometry_folder_that_does_not_exist_is_refused_before_any_work(tmp_path, capsys, demo_osim):
    from upexdyn_mj.cli import main

    for args in (
        ["gravity", "--joint", "elbow", "--model", "demo", "--out", str(tmp_path / "runs")],
        ["convert", str(demo_osim), "-o", str(tmp_path / "demo.xml"), "--no-fit"],
    ):
        assert main(args + ["--geometry", str(tmp_path / "bones")]) == 2
        assert f"--geometry {tmp_path / 'bones'}: no such folder" in capsys.readouterr().err
    assert not (tmp_path / "runs").exists() and not (tmp_path / "demo.xml").exists()
