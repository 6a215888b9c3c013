# The Python module against the geometry it must recover and against the command line it must
# agree with.
import gc
import json
import math
import pathlib
import re
import struct
import subprocess

import numpy as np
import pytest

import cloud2cad


def box_points(size=(60.0, 40.0, 20.0), n=30000, noise=0.02, seed=7):
    """Points on the six faces of an axis-aligned box from the origin, area-uniform, noisy."""
    rng = np.random.default_rng(seed)
    a, b, c = size
    faces = [  # (area, fixed axis, value, the two free axes)
        (a * b, 2, 0.0, (0, 1)), (a * b, 2, c, (0, 1)),
        (a * c, 1, 0.0, (0, 2)), (a * c, 1, b, (0, 2)),
        (b * c, 0, 0.0, (1, 2)), (b * c, 0, a, (1, 2))]
    areas = np.array([f[0] for f in faces])
    which = rng.choice(len(faces), size=n, p=areas / areas.sum())
    pts = np.empty((n, 3))
    for k, (_, axis, value, free) in enumerate(faces):
        m = which == k
        pts[m, axis] = value + rng.normal(0, noise, m.sum())
        for f in free:
            pts[m, f] = rng.uniform(0, size[f], m.sum())
    return pts


def test_numpy_box_converts_into_six_planes_and_a_closed_solid(tmp_path):
    result = cloud2cad.convert(box_points())
    planes = [f for f in result.faces if f["type"] == "plane" and f["points"] > 1000]
    assert len(planes) == 6
    assert result.solid["closed"] and result.solid["valid"]
    assert result.solid["volume"] == pytest.approx(60 * 40 * 20, rel=0.01)
    assert result.labels.dtype == np.int32 and result.labels.shape == (30000,)
    assert (result.labels >= 0).mean() > 0.95
    assert result.residuals.shape == (30000,)
    assert np.abs(result.residuals[result.labels >= 0]).mean() < 0.05
    for kind in {r["kind"] for r in result.relations}:
        assert kind in {"parallel", "perpendicular", "coplanar", "coaxial", "concentric",
                        "equal_radius", "tangent"}
    step, labels, report_file = tmp_path / "box.step", tmp_path / "box.txt", tmp_path / "box.json"
    result.write(step, labels, report_file)
    assert step.read_bytes().startswith(b"ISO-10303-21;")
    assert np.array_equal(np.loadtxt(labels, dtype=np.int32), result.labels)
    report = json.loads(report_file.read_text())
    assert report["solid"]["volume"] == pytest.approx(result.solid["volume"])
    assert len(report["faces"]) == len(result.faces)
    # The report records the files written with it, as the command line's does.
    assert report["files"]["model"] == str(step) and report["files"]["labels"] == str(labels)
    for name in ("box.iges", "box.stl", "box.brep", "box.html", "box.ply"):
        result.write(tmp_path / name)
    triangles = ((tmp_path / "box.stl").stat().st_size - 84) / 50  # binary STL
    assert triangles >= 12 and triangles == int(triangles)
    assert (tmp_path / "box.iges").read_text().count("\n") > 20
    assert (tmp_path / "box.brep").read_text().startswith("DBRep_DrawableShape")
    assert "<html" in (tmp_path / "box.html").read_text()[:2000].lower()
    assert cloud2cad.read(tmp_path / "box.ply").attributes["face"].shape == (30000,)


def test_normals_and_colours_go_with_the_points():
    pts = box_points(n=3000)
    normals = np.zeros_like(pts)
    normals[:, 2] = 1
    scan = cloud2cad.Scan(pts, normals=normals, colors=np.full((3000, 3), 0.5))  # Open3D's 0..1
    assert np.array_equal(scan.normals, normals)
    assert (scan.colors == 128).all() and scan.colors.dtype == np.uint8
    assert (cloud2cad.Scan(pts, colors=np.full((3000, 3), 200, dtype=np.uint8)).colors == 200).all()
    with pytest.raises(cloud2cad.UnusableInput, match="normals: expected 3000 x 3"):
        cloud2cad.Scan(pts, normals=normals[:10])
    with pytest.raises(cloud2cad.UnusableInput, match="colors: row 0"):
        cloud2cad.Scan(pts, colors=np.full((3000, 3), 300.0))
    with pytest.raises(cloud2cad.UsageError, match="not with a Scan"):
        cloud2cad.convert(scan, normals=normals)


def test_arrays_are_views_that_cannot_be_written():
    given = box_points(n=2000)
    scan = cloud2cad.Scan(given)
    pts = scan.points
    assert pts.shape == (2000, 3) and pts.dtype == np.float64
    assert not pts.flags.owndata and not pts.flags.writeable
    assert isinstance(pts.base, cloud2cad.Scan)  # a view on the scan's memory, not a copy
    with pytest.raises(ValueError):
        pts[0, 0] = 1.0
    del scan  # the view keeps its scan alive
    gc.collect()
    garbage = [np.random.default_rng(1).random((2000, 3)) for _ in range(20)]
    assert np.array_equal(pts, given) and len(garbage) == 20
    labels = cloud2cad.convert(given, solid=False).labels
    assert isinstance(labels.base, cloud2cad.Conversion) and not labels.flags.writeable


def run_cli(cli, *args):
    subprocess.run([cli, "--quiet", *map(str, args)], check=True)


def comparable(faces):
    return [(f["type"], f.get("params"), f["points"], f["rms"]) for f in faces]


def test_python_and_cli_give_identical_labels_and_faces(cli, example, kinect, tmp_path):
    for scan_file in (example, kinect):
        labels, report = tmp_path / "labels.txt", tmp_path / "report.json"
        run_cli(cli, "convert", scan_file, "-o", tmp_path / "m.step", "--labels", labels,
                "--report", report, "--force")
        result = cloud2cad.convert(cloud2cad.read(scan_file))
        assert len(result.faces) >= 5
        assert np.array_equal(result.labels, np.loadtxt(labels, dtype=np.int32))
        cli_report = json.loads(report.read_text())
        assert comparable(result.faces) == comparable(cli_report["faces"])
        # The CLI read back the STEP it wrote; the module's conversion wrote no file.
        read_back = cli_report["solid"].pop("read_back", None)
        assert result.solid == cli_report["solid"]
        if result.solid["closed"]:
            assert read_back["solids"] == result.solid["solids"] and read_back["valid"]


def test_a_scene_gives_its_support_and_objects(cli, kinect, tmp_path):
    """Two boxes on a table: the table is the support, each box an object, as the CLI says."""
    result = cloud2cad.convert(cloud2cad.read(kinect))
    assert result.support is not None
    assert result.faces[result.support["face"]]["type"] == "plane"
    assert len(result.objects) == 2
    labels = result.object_labels
    assert labels.dtype == np.int32 and len(labels) == len(result.labels)
    assert set(np.unique(labels)) <= {-2, -1, 0, 1}
    for o in result.objects:
        assert np.count_nonzero(labels == o["id"]) == o["points"]
    assert np.array_equal(labels == -1, result.labels == result.support["face"])
    mine, theirs = tmp_path / "mine.objects.txt", tmp_path / "cli.objects.txt"
    result.write(mine)
    run_cli(cli, "convert", kinect, "-o", tmp_path / "m.step", "--object-labels", theirs)
    written = np.loadtxt(mine, dtype=np.int32)
    assert len(written) == 78 * 90  # per pixel of the range image
    assert np.array_equal(written, np.loadtxt(theirs, dtype=np.int32))
    part = cloud2cad.convert(cloud2cad.read(kinect), scene=False)
    assert part.support is None and part.objects == []
    assert not part.object_labels.any()


def test_numpy_points_convert_as_the_same_points_in_a_file(cli, example, tmp_path):
    points = cloud2cad.read(example).points
    xyz = tmp_path / "points.xyz"
    np.savetxt(xyz, points, fmt="%.17g")
    labels = tmp_path / "labels.txt"
    run_cli(cli, "convert", xyz, "-o", tmp_path / "m.brep", "--labels", labels)
    result = cloud2cad.convert(np.array(points))
    assert np.array_equal(result.labels, np.loadtxt(labels, dtype=np.int32))


def test_fit_gives_a_cylinders_parameters():
    rng = np.random.default_rng(3)
    t = rng.uniform(0, 2 * math.pi, 4000)
    z = rng.uniform(-10, 10, 4000)
    r = 7.5 + rng.normal(0, 0.01, 4000)
    face = cloud2cad.fit(np.column_stack([r * np.cos(t) + 1, r * np.sin(t) - 2, z]))
    assert face["type"] == "cylinder"
    assert face["params"]["radius"] == pytest.approx(7.5, abs=0.01)
    assert abs(face["params"]["axis_dir"][2]) == pytest.approx(1, abs=1e-3)
    assert {c["type"] for c in face["candidates"]} >= {"plane", "cylinder"}
    assert cloud2cad.fit(np.column_stack([r * np.cos(t), r * np.sin(t), z]),
                         kind="plane")["type"] == "plane"


# Writers of the same points in every format read_scan takes.
def write_ply(path, p):
    path.write_text("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\n"
                    "property double y\nproperty double z\nend_header\n" % len(p)
                    + "".join("%.17g %.17g %.17g\n" % tuple(q) for q in p))


def write_pcd(path, p):
    path.write_text("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\n"
                    "COUNT 1 1 1\nWIDTH %d\nHEIGHT 1\nPOINTS %d\nDATA ascii\n" % (len(p), len(p))
                    + "".join("%.17g %.17g %.17g\n" % tuple(q) for q in p))


def write_csv(path, p):
    path.write_text("x,y,z\n" + "".join("%.17g,%.17g,%.17g\n" % tuple(q) for q in p))


def write_off(path, p):  # a fan of triangles over the points, so that the mesh is valid
    tris = [(0, i, i + 1) for i in range(1, len(p) - 1)]
    path.write_text("OFF\n%d %d 0\n" % (len(p), len(tris))
                    + "".join("%.17g %.17g %.17g\n" % tuple(q) for q in p)
                    + "".join("3 %d %d %d\n" % t for t in tris))


def write_obj(path, p):
    path.write_text("".join("v %.17g %.17g %.17g\n" % tuple(q) for q in p)
                    + "".join("f 1 %d %d\n" % (i + 1, i + 2) for i in range(1, len(p) - 1)))


def write_las(path, p, version_minor):
    """LAS 1.2 point format 0, or LAS 1.4 point format 6 (64-bit count, legacy count 0)."""
    scale, fmt = 0.001, (0 if version_minor == 2 else 6)
    header_size, record = (227, 20) if version_minor == 2 else (375, 30)
    h = bytearray(header_size)
    h[0:4] = b"LASF"
    h[24], h[25] = 1, version_minor
    struct.pack_into("<HIIBH", h, 94, header_size, header_size, 0, fmt, record)
    struct.pack_into("<I", h, 107, len(p) if version_minor == 2 else 0)
    struct.pack_into("<ddd", h, 131, scale, scale, scale)
    lo, hi = p.min(axis=0), p.max(axis=0)
    struct.pack_into("<dddddd", h, 179, hi[0], lo[0], hi[1], lo[1], hi[2], lo[2])
    if version_minor == 4:
        struct.pack_into("<Q", h, 247, len(p))
    body = bytearray()
    for i, q in enumerate(p):
        rec = bytearray(record)
        struct.pack_into("<iiiH", rec, 0, *np.round(q / scale).astype(int), 100 + i)
        body += rec
    path.write_bytes(bytes(h) + bytes(body))


def test_every_format_the_cli_reads_is_read(tmp_path):
    p = np.round(box_points(n=50, noise=0), 3)
    writers = {"a.ply": write_ply, "a.pcd": write_pcd, "a.csv": write_csv, "a.off": write_off,
               "a.obj": write_obj,
               "a.xyz": lambda f, q: np.savetxt(f, q, fmt="%.17g"),
               "a12.las": lambda f, q: write_las(f, q, 2),
               "a14.las": lambda f, q: write_las(f, q, 4)}
    formats = set()
    for name, write in writers.items():
        write(tmp_path / name, p)
        scan = cloud2cad.read(tmp_path / name)
        formats.add(scan.format)
        assert np.allclose(scan.points, p, atol=1e-9), name
    assert formats == {"ply", "pcd", "xyz", "off", "obj", "las"}
    las = cloud2cad.read(tmp_path / "a14.las")
    assert np.array_equal(las.intensities, 100 + np.arange(50, dtype=np.float32))
    assert set(las.attributes) >= {"classification", "return_number", "number_of_returns"}
    stl = tmp_path / "a.stl"
    stl.write_text("solid t\n" + "".join(
        "facet normal 0 0 1\nouter loop\n" + "".join("vertex %.17g %.17g %.17g\n" % tuple(p[j])
                                                    for j in (0, i, i + 1))
        + "endloop\nendfacet\n" for i in range(1, 10)) + "endsolid t\n")
    mesh = cloud2cad.read(stl)
    assert mesh.format == "stl" and mesh.triangles.shape == (9, 3)


def test_errors_are_exceptions_of_the_clis_categories(tmp_path, example):
    with pytest.raises(cloud2cad.FileNotFound) as e:
        cloud2cad.read(tmp_path / "none.ply")
    assert isinstance(e.value, FileNotFoundError) and e.value.code == "file_not_found"
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\nx\n")
    with pytest.raises(cloud2cad.MalformedFile, match="bad.ply"):
        cloud2cad.read(bad)
    with pytest.raises(cloud2cad.UnusableInput, match="3 x 2"):
        cloud2cad.convert(np.zeros((3, 2)))
    with pytest.raises(cloud2cad.UnusableInput, match="row 1"):
        cloud2cad.convert(np.array([[0, 0, 0], [np.nan, 0, 0], [1, 1, 1]]))
    with pytest.raises(cloud2cad.UsageError, match="blob"):
        cloud2cad.fit(box_points(n=500), kind="blob")
    result = cloud2cad.convert(cloud2cad.read(example), solid=False)
    out = tmp_path / "m.step"
    result.write(out)
    with pytest.raises(cloud2cad.OutputExists, match="overwrite=True"):
        result.write(out)
    result.write(out, overwrite=True)
    with pytest.raises(cloud2cad.OutputExists, match="is an input"):
        result.write(example.with_suffix(".ply"), overwrite=True)
    with pytest.raises(cloud2cad.UsageError):
        result.write(tmp_path / "m.docx")
    with pytest.raises(cloud2cad.UsageError, match="two files of one kind"):
        result.write(tmp_path / "a.step", tmp_path / "b.brep")
    with pytest.raises(cloud2cad.IoError, match="does not exist"):
        result.write(tmp_path / "no" / "folder.step")
    with pytest.raises(cloud2cad.UsageError, match="callable"):
        cloud2cad.convert(box_points(n=500), progress=1)
    latin1 = tmp_path / "latin1.xyz"
    latin1.write_bytes(b"1 2 3\n4 5 \xe9\n")
    with pytest.raises(cloud2cad.MalformedFile, match=r"\\xe9"):
        cloud2cad.read(latin1)
    assert isinstance(cloud2cad.UsageError("x"), cloud2cad.Error)


def test_progress_is_reported_and_its_exceptions_raised(example):
    stages = []
    cloud2cad.convert(cloud2cad.read(example), solid=False,
                      progress=lambda stage, fraction: stages.append((stage, fraction)))
    assert stages and all(0 <= f <= 1 for _, f in stages)

    def stop(stage, fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cloud2cad.convert(cloud2cad.read(example), solid=False, progress=stop)


def test_index_and_search_find_the_model_a_scan_shows(cli, tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    parts = ("flange", "l_bracket", "wrench")
    for part in parts:
        run_cli(cli, "synth", part, "-o", tmp_path / (part + ".ply"), "--views", "3",
                "--resolution", "96,96", "--noise", "0.001")
    run_cli(cli, "models", models)
    library = tmp_path / "library.json"
    counts = cloud2cad.index(models, library)
    assert counts["added"] == counts["models"] > 20 and counts["failed"] == 0
    assert cloud2cad.index(models, library)["unchanged"] == counts["models"]
    for part in parts:
        found = cloud2cad.search(str(tmp_path / (part + ".ply")), library, k=3)
        assert pathlib.Path(found["results"][0]["path"]).stem == part
        assert len(found["results"][0]["pose"]) == 4
    cli_found = json.loads(subprocess.run(
        [cli, "search", tmp_path / "wrench.ply", "-l", library, "-k", "3", "--json"],
        check=True, capture_output=True, text=True).stdout)
    assert found["results"] == cli_found["results"]


def test_help_documents_every_option():
    for fn in (cloud2cad.read, cloud2cad.convert, cloud2cad.fit, cloud2cad.index,
               cloud2cad.search):
        signature, body = fn.__doc__.split("\n", 1)
        names = set(re.findall(r"(\w+): ", signature)) - {"data", "path", "folder", "library"}
        assert names, signature
        for name in names:
            assert name + ":" in body or name + "=" in body, (signature, name)


def test_freecad_macro_imports_the_bundled_scan_as_one_valid_closed_solid(example, tmp_path):
    """The macro headless in FreeCAD's own Python: one Part::Feature, one valid closed solid with
    the part's volume, its faces' kinds recorded."""
    import os
    from conftest import SOURCE_DIR
    env = dict(os.environ, C2C_SCAN=str(example), C2C_SAVE=str(tmp_path / "scan.FCStd"))
    macro = SOURCE_DIR / "python" / "freecad" / "ImportScanAsSolid.FCMacro"
    run = subprocess.run(["freecadcmd", str(macro)], env=env, capture_output=True, text=True,
                         timeout=600)
    assert "closed solid" in run.stdout, run.stdout + run.stderr
    env = dict(os.environ, C2C_DOC=str(tmp_path / "scan.FCStd"))
    check = subprocess.run(
        ["freecadcmd", str(pathlib.Path(__file__).with_name("freecad_document_check.py"))],
        env=env, capture_output=True, text=True, timeout=600)
    features = [line.split() for line in check.stdout.splitlines()
                if line.startswith("C2C_FEATURE")]
    assert len(features) == 1, check.stdout + check.stderr
    _, solids, valid, closed, volume, faces, kinds, mismatched = features[0]
    assert (solids, valid, closed) == ("1", "1", "1")
    hole = math.pi * 8 ** 2 * 20
    assert float(volume) == pytest.approx(60 * 40 * 20 - hole, rel=0.01)
    # Turntable views from above never see the bottom: the solid closes it with an inferred plane.
    assert sorted(kinds.split(",")) == ["cylinder"] + ["plane"] * 5 + ["plane_(inferred)"]
    assert int(faces) == 7
    assert mismatched == "0"  # each face's recorded kind is its surface's type, in face order
