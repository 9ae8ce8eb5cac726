"""Rendering many scenes (a dataset of variations): one task per scene, each rendered whole in one
process, here one after the other or on a Dask cluster (:meth:`inbetweener.outputs.cluster.Cluster.run_many`)."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..fileio import write_atomic
from .writers import film_kinds

FORMATS = film_kinds()  # one file a scene: the writers of whole films


def outputs(sources: list[str], folder: str | Path, fmt: str = "mp4") -> list[str]:
    """The output of each scene file: FOLDER/STEM.FMT; two scenes with one stem are refused."""
    if fmt not in FORMATS:
        raise InputError(f"unknown format {fmt!r}; expected one of {', '.join(FORMATS)}", "format")
    out, seen = [], {}
    for src in sources:
        stem = Path(src).stem
        if stem in seen:
            raise InputError(f"{src!r} and {seen[stem]!r} would both render to {stem}.{fmt}", "scenes")
        seen[stem] = src
        out.append(str(Path(folder) / f"{stem}.{fmt}"))
    return out


def render_one(source, output: str, settings: dict, workers: int = 1):
    """One scene rendered whole in this process, into ``output`` when this process sees its folder
    (the folder holds the client's token), else returned as the file's bytes: ``(output, bytes or None)``,
    or ``(output, InputError)`` for bad input, which a cluster does not retry."""
    import tempfile

    from ..interop.sources import load_scene
    from .chunked import _sees
    from .render import render

    settings = dict(settings)
    token = settings.pop("token", None)
    try:
        scene = load_scene(source)
        if _sees(output, token):
            render(scene, output, workers=workers, progress=False, **settings)
            return output, None
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / Path(output).name
            render(scene, str(path), workers=workers, progress=False, **settings)
            return output, path.read_bytes()
    except InputError as e:
        return output, e.at(file=e.file or str(source))


def render_many(
    sources: list[str],
    folder: str | Path,
    fmt: str = "mp4",
    runner=None,
    transfer: str = "auto",
    progress: bool = True,
    workers: int = 1,
    **settings,
) -> list[str]:
    """Render every scene file of ``sources`` to FOLDER/STEM.FMT; ``runner(jobs)`` runs the jobs
    ``(source, output, settings)`` and yields ``(output, result)`` as each ends (default: one after
    the other, here, drawn by ``workers`` processes).  Returns the outputs written."""
    from .chunked import folder_token
    from .render import Progress

    outs = outputs(sources, folder, fmt)
    with folder_token(Path(folder) if transfer == "auto" else None) as token:
        jobs = [
            (str(Path(src).resolve()), str(Path(out).resolve()), dict(settings, token=token))
            for src, out in zip(sources, outs)
        ]
        by_output = dict(zip((j[1] for j in jobs), outs))
        bar = Progress(len(jobs), unit="scenes") if progress and jobs else None
        run = runner or (lambda jobs: (render_one(*job, workers=workers) for job in jobs))
        for output, result in run(jobs):
            if isinstance(result, InputError):
                raise result
            if result is not None:
                write_atomic(by_output[output], result)
            if bar:
                bar.step()
    return outs
