"""``camber``: the camber line of a .dat file, or of a folder of them, from the command line.

``camber FILE.dat`` prints the section parameters (``--json``: the full answer of
``POST /v1/camber``; ``--png``: a picture); ``camber batch DIR --out results.jsonl`` writes one
JSON line per file, on the compute pool of the service or (``--url``) through a running one;
``camber surface MESH`` computes the camber surface of a wing or blade on that pool; ``camber
compare NOMINAL MEASURED`` compares a measured section with its nominal. None needs FastAPI or
pydantic.
"""

from __future__ import annotations

from ..compute.threads import pin_threads

# Before numpy loads (below), as in a worker: one file is computed in this process, and
# OpenBLAS sizes its thread pool when it is loaded.
pin_threads()

import argparse  # noqa: E402
import asyncio  # noqa: E402
import io  # noqa: E402
import os  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Mapping, Sequence  # noqa: E402
from pathlib import Path  # noqa: E402

import orjson  # noqa: E402
from PIL import Image  # noqa: E402

import camberline  # noqa: E402

from ..answer import camber_answer, elements_answer  # noqa: E402
from ..compute.surface import SurfaceOptions  # noqa: E402
from ..compute.task import (  # noqa: E402
    NO_LIMITS,
    Blade,
    Elements,
    Options,
    Section,
    extract,
    extract_elements,
)
from . import batch, surface  # noqa: E402
from .text import ROUND_OFF, shown  # noqa: E402

__all__ = ["PICTURE", "ROUND_OFF", "blade_table", "elements_table", "main", "picture", "shown",
           "stacked", "table"]

PICTURE = (camberline.ImageKind.DISTANCE, camberline.ImageKind.RIDGE)
"""The images stacked into ``--png``: the distance field, then the outline and camber line
over the ridge."""

_BLADE = Blade()


def _add_options(parser: argparse.ArgumentParser, outline_default: str) -> None:
    # The core's extraction options, each as Options.info() declares it; outline_default:
    # what no --outline reads the points as.
    group = parser.add_argument_group("extraction options (as in POST /v1/camber)")
    for info in camberline.Options.info():
        flag, shown = "--" + info.name.replace("_", "-"), info.default
        if info.name == "outline":
            shown = outline_default
        default = "" if shown is None else f" (default {shown})"
        if info.choices is not None:
            group.add_argument(flag, choices=list(info.choices), default=info.default,
                               help=f"{info.help}{default}")
        elif info.bounds is not None:
            group.add_argument(flag, type=int, metavar="N", help=f"{info.help} From "
                               f"{info.bounds.lo} to {info.bounds.hi}.")
        else:
            group.add_argument(flag, action="store_true", help=info.help)
    blade = parser.add_argument_group("blade parameters (the blade option of POST /v1/camber)")
    blade.add_argument("--blade", action="store_true",
                       help="also the turbomachinery parameters: metal angles, edge circles, "
                       "wedges, area properties")
    blade.add_argument("--axial", type=_direction, metavar="AX,AY",
                       help="the direction angles are measured from (default "
                       f"{','.join(f'{c:g}' for c in _BLADE.axial)}; a negative first "
                       "component as --axial=-1,0); implies --blade")
    blade.add_argument("--pitch", type=float, metavar="P",
                       help="cascade spacing normal to axial, input units: adds the throat and "
                       "the solidity; implies --blade")


def _direction(text: str) -> tuple[float, float]:
    try:
        ax, ay = surface.parse_vector(text)
    except ValueError:  # a number that is none, or not two of them
        raise argparse.ArgumentTypeError(f"{text!r} is not two numbers AX,AY") from None
    return ax, ay


def _blade(args: argparse.Namespace) -> Blade | None:
    asked = args.blade or args.axial is not None or args.pitch is not None
    return Blade(axial=args.axial or _BLADE.axial, pitch=args.pitch) if asked else None


def _extraction(args: argparse.Namespace) -> camberline.Options:
    """The core's options of :func:`_add_options`, checked by the core (OptionError)."""
    return camberline.Options(**{info.name: getattr(args, info.name)
                                 for info in camberline.Options.info()})


def _options(args: argparse.Namespace, images: Sequence[camberline.ImageKind] = ()) -> Options:
    return Options(_extraction(args), images=frozenset(images), blade=_blade(args))


def table(name: str, result: camberline.CamberResult) -> str:
    """The section parameters of ``result`` as aligned text lines.

    Examples
    --------
    >>> print(table("naca4412", camberline.extract_camber(camberline.naca("4412"))).splitlines()[4])
      max thickness  0.1200 at 0.300
    >>> print(table("naca0012", camberline.extract_camber(camberline.naca("0012"))).splitlines()[3])
      max camber     0.0000 at ...
    """
    rows = [
        ("chord", f"{result.chord:.6g}"),
        ("angle", f"{shown(result.angle_deg, '.2f')} deg"),
        ("max camber", f"{shown(result.max_camber, '.4f')} at {result.max_camber_at:.3f}"),
        ("max thickness", f"{result.max_thickness:.4f} at {result.max_thickness_at:.3f}"),
        ("LE radius", f"{shown(result.le_radius, '.4f')}"),
        ("TE thickness", f"{shown(result.te_thickness, '.4f')}"),
        ("input", f"{result.input_kind}, {result.points_used} points"),
        ("noise", f"{result.noise:.2e}" if result.noise else "0 (design coordinates)"),
        *(("warning", f"{warning.code}: {warning.detail}") for warning in result.warnings),
    ]
    title = (f"{name}: {result.method}, {result.convention}, {result.outline} outline, "
             f"{result.resolution} cells" + (", plain" if result.plain else "")
             + " (lengths: fractions of the chord)")
    return _aligned(title, rows)


def blade_table(blade: camberline.BladeParameters, axial: Sequence[float]) -> str:
    """The blade parameters as aligned text lines, as :func:`table` prints them.

    Examples
    --------
    >>> result = camberline.extract_camber(camberline.naca("4412", 301))
    >>> print(blade_table(camberline.blade_parameters(result, pitch=0.8), (1, 0)).splitlines()[1])
      inlet angle    10.83 deg
    """
    scale = blade.chord

    def degrees(value: float) -> str:
        return f"{shown(value, '.2f')} deg"

    def length(value: float) -> str:
        return shown(value, ".6g", scale)

    def point(xy: Sequence[float]) -> str:
        return f"({length(xy[0])}, {length(xy[1])})"

    def circle(found: camberline.EdgeCircle | None) -> str:
        if found is None:
            return "none (sharp or square)"
        return (f"radius {found.radius:.6g} at {point(found.centre)}, residual "
                f"{found.residual:.2g}")

    rows = [
        ("inlet angle", degrees(blade.inlet_angle_deg)),
        ("outlet angle", degrees(blade.outlet_angle_deg)),
        ("camber angle", degrees(blade.camber_angle_deg)),
        ("stagger", degrees(blade.stagger_deg)),
        ("LE circle", circle(blade.le_circle)),
        ("TE circle", circle(blade.te_circle)),
        ("LE wedge", degrees(blade.le_wedge_deg)),
        ("TE wedge", degrees(blade.te_wedge_deg)),
        ("chord", f"{blade.chord:.6g}"),
        ("axial chord", f"{blade.axial_chord:.6g}"),
        ("camber length", f"{blade.camber_length:.6g}"),
        ("max thickness", f"{blade.max_thickness:.6g} at {blade.max_thickness_at:.3f}"),
        ("area", f"{blade.area:.6g}"),
        ("centroid", point(blade.centroid)),
        ("Ixx Iyy Ixy", " ".join(shown(value, ".6g", scale**4)
                                 for value in (blade.ixx, blade.iyy, blade.ixy))),
    ]
    if blade.throat is not None:
        assert blade.throat_points is not None and blade.solidity is not None
        near, far = blade.throat_points
        rows += [("throat", f"{blade.throat:.6g} from {point(near)} to {point(far)}"),
                 ("solidity", f"{blade.solidity:.4f}")]
    title = ("blade: angles counter-clockwise from axial ({:g}, {:g}), lengths in input "
             "units".format(*axial))
    return _aligned(title, rows)


def elements_table(name: str, found: camberline.MultiElementResult) -> str:
    """The configuration of a multi-element section as aligned text lines: each element's
    chord, angle to the main element, leading and trailing edges, and each gap and overlap.

    Examples
    --------
    >>> flap = 0.3 * camberline.naca("4412") + [1.05, -0.08]
    >>> found = camberline.extract_elements([camberline.naca("2412"), flap])
    >>> print(elements_table("config", found))  # doctest: +NORMALIZE_WHITESPACE
    config: 2 elements, main element 1 (lengths in input units, angles counter-clockwise
    from the main chord)
      element 1 (main)  chord 1, angle 0.00 deg, LE (0.0000, 0.0000), TE (1.0000, 0.0000)
      element 2         chord 0.300001, angle 0.00 deg, LE (1.0500, -0.0800), TE (1.3500, -0.0800)
      gap 1-2           0.0903 from (1.0000, 0.0000) to (1.0551, -0.0715); overlap -0.0500
    """
    scale = found.elements[found.main].chord

    def point(xy: Sequence[float]) -> str:
        return f"({shown(xy[0], '.4f', scale)}, {shown(xy[1], '.4f', scale)})"

    def label(k: int) -> str:
        names = [found.names[k]] if found.names[k] else []
        names += ["main"] if k == found.main else []
        return f"element {k + 1}" + (f" ({', '.join(names)})" if names else "")

    rows = [(label(k), f"chord {element.chord:.6g}, angle "
                       f"{shown(float(found.angle_deg[k]), '.2f')} deg, LE "
                       f"{point(element.leading_edge)}, TE {point(element.trailing_edge)}")
            for k, element in enumerate(found.elements)]
    rows += [(f"gap {k + 1}-{k + 2}", f"{found.gap[k]:.4f} from {point(ends[0])} to "
                                      f"{point(ends[1])}; overlap "
                                      f"{shown(float(found.overlap[k]), '.4f', scale)}")
             for k, ends in enumerate(found.gap_points)]
    title = (f"{name}: {len(found.elements)} elements, main element {found.main + 1} (lengths "
             "in input units, angles counter-clockwise from the main chord)")
    return _aligned(title, rows)


def _aligned(title: str, rows: Sequence[tuple[str, str]]) -> str:
    width = max(len(label) for label, _ in rows)
    return "\n".join([title, *(f"  {label:<{width}}  {value}" for label, value in rows)])


def picture(images: Mapping[camberline.ImageKind, bytes]) -> bytes:
    """The :data:`PICTURE` images, stacked on white, as one PNG."""
    return stacked([images[kind] for kind in PICTURE])


def stacked(pngs: Sequence[bytes]) -> bytes:
    """PNG images one above the other, on white, as one PNG."""
    pictures = [Image.open(io.BytesIO(png)).convert("RGBA") for png in pngs]
    gap = 8
    canvas = Image.new("RGBA", (max(image.width for image in pictures),
                                sum(image.height for image in pictures)
                                + gap * (len(pictures) - 1)), "white")
    top = 0
    for image in pictures:
        canvas.alpha_composite(image, (0, top))  # transparent outside the section: white
        top += image.height + gap
    buffer = io.BytesIO()
    canvas.convert("RGB").save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def _one(argv: Sequence[str]) -> int:
    parser = argparse.ArgumentParser(
        prog="camber", description="Mean camber line and section parameters of a .dat file.",
        epilog="A folder of files: camber batch DIR --out results.jsonl (see camber batch -h). "
        "A wing or blade: camber surface MESH.stl --out surface.obj (see camber surface -h). "
        "A measured section against its nominal: camber compare NOMINAL MEASURED.",
    )
    parser.add_argument("file", type=Path, help="a Selig or Lednicer .dat file, or one with a "
                        "block per element of a multi-element section")
    parser.add_argument("--json", action="store_true",
                        help="print the full answer, as POST /v1/camber gives it")
    parser.add_argument("--png", type=Path, metavar="OUT.png",
                        help="write a picture of the distance field, outline and camber line")
    _add_options(parser, outline_default="auto")
    args = parser.parse_args(argv)
    if args.file.is_dir():
        parser.error(f"{args.file} is a folder: `camber batch {args.file} --out "
                     "results.jsonl` writes a line for each of its .dat files")
    try:
        text = camberline.decode_text(args.file.read_bytes())
    except OSError as error:
        parser.error(f"cannot read {args.file}: {error.strerror}")
    if _several_elements(text):
        return _elements(args, text)
    section = Section(dat=text, options=_options(args, PICTURE if args.png else ()))
    try:
        extraction = extract(section, NO_LIMITS)
    except camberline.CamberError as error:
        print(f"camber: {args.file}: {error.code}: {error.message}", file=sys.stderr)
        return 1
    if args.png:
        assert extraction.images is not None
        args.png.write_bytes(picture(extraction.images))
    if args.json:
        print(orjson.dumps(camber_answer(extraction), option=orjson.OPT_INDENT_2).decode())
    else:
        print(table(args.file.name, extraction.result))
        if extraction.blade is not None:
            assert section.options.blade is not None
            print(blade_table(extraction.blade, section.options.blade.axial))
    return 0


def _several_elements(text: str) -> bool:
    """Whether a file holds the blocks of several elements (an unreadable one is left to the
    single section's reading, which says why)."""
    try:
        return len(camberline.read_dat_elements(text)) > 1
    except camberline.CamberError:
        return False


def _elements(args: argparse.Namespace, text: str) -> int:
    """``camber FILE`` for a multi-element file: a table per element and the configuration
    (``--json``: the answer of POST /v1/camber/elements; ``--png``: each element's picture,
    front to back)."""
    elements = Elements(dat=text, options=_options(args, PICTURE if args.png else ()))
    try:
        extraction = extract_elements(elements, NO_LIMITS)
    except camberline.CamberError as error:
        print(f"camber: {args.file}: {error.code}: {error.message}", file=sys.stderr)
        return 1
    if args.png:
        args.png.write_bytes(stacked([picture(element.images) for element in
                                      extraction.elements if element.images is not None]))
    if args.json:
        print(orjson.dumps(elements_answer(extraction), option=orjson.OPT_INDENT_2).decode())
        return 0
    found = extraction.result
    for k, element in enumerate(extraction.elements):
        name = found.names[k] or f"element {k + 1}"
        print(table(f"{args.file.name} {name}", element.result))
        if element.blade is not None:
            assert elements.options.blade is not None
            print(blade_table(element.blade, elements.options.blade.axial))
    print(elements_table(args.file.name, found))
    return 0


def _batch(argv: Sequence[str]) -> int:
    parser = argparse.ArgumentParser(
        prog="camber batch",
        description="One JSON line per .dat file of a folder, appended to --out; files "
        "already in it are skipped, so a run that stopped resumes.",
    )
    parser.add_argument("folder", type=Path, help="folder of .dat files")
    parser.add_argument("--out", type=Path, required=True, help="JSON Lines file to append to")
    parser.add_argument("--shard", type=batch.parse_shard, default=(0, 1), metavar="I/N",
                        help="only the files whose index in name order is I modulo N")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="local processes (default: one per CPU)")
    parser.add_argument("--url", help="send the files to the service at this URL instead")
    parser.add_argument("--concurrency", type=int, default=8,
                        help="requests in flight with --url (default 8)")
    parser.add_argument("--retries", type=int, default=5,
                        help="tries again per file after a 503 or no connection (default 5)")
    _add_options(parser, outline_default="auto")
    args = parser.parse_args(argv)
    if not args.folder.is_dir():
        parser.error(f"{args.folder} is not a folder")
    if min(args.workers, args.concurrency) < 1 or args.retries < 0:
        parser.error("--workers and --concurrency must be at least 1, --retries at least 0")

    if args.url:
        # Imported here: a local run has no use for the HTTP client, nor has a base install.
        try:
            import httpx
        except ImportError:
            parser.error("--url needs httpx: pip install 'camberline[service]'")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    shard = batch.dat_files(args.folder, args.shard)
    done = batch.resume(args.out)
    files = [path for path in shard if path.name not in done]
    options = _options(args)
    started, startup_s = time.perf_counter(), 0.0
    with batch.ResultFile(args.out, len(files)) as sink:
        if args.url:
            from .fanout import fan_out

            try:
                asyncio.run(fan_out(files, options, args.url, concurrency=args.concurrency,
                                    retries=args.retries, record=sink.write))
            except httpx.TransportError as error:
                print(f"camber: cannot reach {args.url}: {error or 'no connection'}; nothing "
                      f"was written to {args.out}", file=sys.stderr)
                return 1
        else:
            startup_s = asyncio.run(
                batch.compute_locally(files, options, args.workers, sink.write))
    elapsed = time.perf_counter() - started
    whole = batch.process_seconds()  # from the command's start: Python's and its imports too
    print(f"{len(shard)} files: {sink.results} results, {sink.errors} errors, "
          f"{len(shard) - len(files)} already in {args.out}; {len(files)} done in "
          f"{whole:.2f} s from the command's start ({_rate(len(files), whole)} files/s"
          + (f"; {_rate(len(files), elapsed - startup_s)} files/s once its {args.workers} "
             f"workers were up" if startup_s else "") + ")")
    return 0


def _surface(argv: Sequence[str]) -> int:
    parser = argparse.ArgumentParser(
        prog="camber surface",
        description="The camber surface of a wing or blade, and its section parameters along "
        "the span, as POST /v1/camber/surface gives them; the stations are computed in "
        "parallel, with a progress bar on stderr.",
    )
    suffixes = ", ".join(f".{kind}" for kind in camberline.MeshFormat)
    parser.add_argument("file", type=Path,
                        help=f"a mesh file ({suffixes}) or sections as JSON (.json)")
    parser.add_argument("--stations", type=surface.parse_stations, metavar="N|S1,S2,...",
                        help="a count spread over the span, or span positions (a mesh only; "
                        f"default {camberline.DEFAULT_STATIONS})")
    parser.add_argument("--cut", choices=list(camberline.Cut), default=camberline.Cut.PLANE,
                        help="planes normal to the span axis, or cylinders about it (a rotor "
                        "blade's sections)")
    parser.add_argument("--axis", type=surface.parse_vector, metavar="X,Y,Z",
                        help="the span direction, or the cylinders' axis (required there); "
                        "default: the mesh's longest principal axis")
    parser.add_argument("--axis-point", type=surface.parse_vector, metavar="X,Y,Z",
                        help="a point of the axis, where span positions start (default 0,0,0)")
    parser.add_argument("--out", type=Path, metavar="SURFACE.obj",
                        help="write the camber surface as a mesh, its format by the suffix")
    parser.add_argument("--json", type=Path, metavar="SPANWISE.json",
                        help="write the answer of POST /v1/camber/surface (its mesh in --out)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="local processes (default: one per CPU)")
    _add_options(parser, outline_default="polygon for a mesh's cuts, auto for sections")
    args = parser.parse_args(argv)
    if args.out is not None and args.out.suffix.lower()[1:] not in tuple(camberline.MeshFormat):
        parser.error(f"--out: a mesh file {suffixes}")
    if args.workers < 1:
        parser.error("--workers must be at least 1")
    options = SurfaceOptions(
        _extraction(args), stations=args.stations, span_axis=args.axis,
        cut=camberline.Cut(args.cut), axis_point=args.axis_point, blade=_blade(args))
    return surface.run(args.file, options, workers=args.workers, out=args.out,
                       json_out=args.json)


def _rate(count: int, seconds: float) -> str:
    return f"{count / seconds if seconds > 0 else 0:.0f}"


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``camber`` with ``argv`` (default: the command line); returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        if argv[:1] == ["surface"]:
            return _surface(argv[1:])
        if argv[:1] == ["compare"]:
            from . import compare  # here: its picture and answer are of no use elsewhere

            return compare.run(argv[1:])
        return _batch(argv[1:]) if argv[:1] == ["batch"] else _one(argv)
    except camberline.OptionError as error:  # before any file is read
        print(f"camber: {error.code}: {error.message}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # Whoever read the output left early (``camber f.dat --json | head``): no traceback.
        # stdout goes to devnull so that the interpreter's last flush stays quiet too.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
