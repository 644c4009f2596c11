"""Where processes keep the files they write for themselves (`mrseat.scratch`): a forked pool
worker gets its own directory and it is gone when the worker ends (they end without `atexit`);
an extracted FMU whose folder went is extracted again."""

import multiprocessing
import shutil
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from mrseat import fmu_slaves, scratch


def _write_probe() -> str:
    d = scratch.directory()
    (d / "probe").write_text("x")
    return str(d)


def test_a_forked_worker_has_its_own_directory_and_it_goes_with_the_worker():
    parent = scratch.directory()
    context = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        child = Path(pool.submit(_write_probe).result())
        assert child != parent
        assert (child / "probe").is_file()
    assert not child.exists()
    assert parent.is_dir()


def test_an_fmu_whose_extraction_went_is_extracted_again(damper_fmu_path):
    first = fmu_slaves.load_fmu(damper_fmu_path)
    assert fmu_slaves.load_fmu(damper_fmu_path) is first
    shutil.rmtree(first.unzipdir)
    again = fmu_slaves.load_fmu(damper_fmu_path)
    assert again is not first
    assert Path(again.unzipdir, "modelDescription.xml").is_file()
