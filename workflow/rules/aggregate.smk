# Every run's artifacts gathered into the datasets the analysis reads.

from kat.aggregate import DATASETS


rule aggregate:
    input:
        ne=ne_cell_outputs(),
        td=td_cell_outputs(),
    output:
        **{d.replace(".", "_"): f"{RESULTS}/aggregate/{d}" for d in DATASETS},
    log:
        f"{RESULTS}/logs/aggregate.log",
    benchmark:
        f"{RESULTS}/benchmarks/aggregate.tsv"
    params:
        results=RESULTS,
        kat_source=KAT_SOURCE,
    threads: 1
    resources:
        mem_mb=4000,
        runtime=20,
    localrule: True
    script:
        "../scripts/aggregate.py"
