"""Every script in benchmarks/ still runs (a benchmark that the README's profile cites
had once silently stopped running). Each is run at a tiny size in a child process; the
figures themselves are not checked here (timings on a shared machine are not a test)."""
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"

# script -> arguments that make it tiny (a new script must add its line here)
SMOKE = {
    "bench_cache.py": ["--smoke", "--methods", "symmetric", "--vectorize", "0", "--advance", "1",
                       "--steps", "1"],
    "bench_contact.py": ["--cases", "demo", "--repeat", "1", "--min-group", "10",
                         "--step-steps", "1"],
    "bench_contention.py": ["--end", "0.002", "--rounds", "1", "--only", "quiet, 1 thread",
                            "busy, 1 thread"],
    "bench_crushing.py": ["--until", "0.01", "--steps", "2", "--rounds", "1",
                          "--set", "ice.length=2", "--set", "ice.width=2"],
    "bench_formulations.py": ["--steps", "1", "--warmup", "1", "--rounds", "1",
                              "--cases", "lattice", "--lattice", "6,6,5"],
    "bench_history.py": [".", "--rounds", "1", "--smoke"],
    "bench_memory.py": ["--sizes", "6", "--cases", "lattice", "--steps", "1"],
    "bench_neighbors.py": ["--sizes", "6", "--repeat", "1"],
    "bench_order.py": ["--steps", "1"],
    "bench_pysph.py": ["--steps", "2", "--skip-pysph"],
    "bench_scaling.py": ["--sizes", "6", "--seconds", "0.1"],
    "bench_startup.py": ["--steps", "2", "--smoke"],
    "bench_step.py": ["--steps", "2", "--sizes", "6", "--profile-size", "6"],
    "bench_threads.py": ["--steps", "1", "--rounds", "1"],
    "bench_symmetry.py": ["--spacing", "0.25", "--advance", "2", "--steps", "1", "--rounds", "1",
                          "--threads", "1"],
}


def test_every_benchmark_script_has_a_smoke_line():
    scripts = sorted(p.name for p in BENCH.glob("bench_*.py"))
    assert scripts == sorted(SMOKE), "add the new benchmark's tiny arguments to SMOKE"


@pytest.mark.parametrize("script", sorted(SMOKE))
def test_benchmark_runs_at_a_tiny_size(script, tmp_path):
    r = subprocess.run([sys.executable, str(BENCH / script), *SMOKE[script]], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode == 0, f"{script}:\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    assert r.stdout.strip(), f"{script} printed nothing"
