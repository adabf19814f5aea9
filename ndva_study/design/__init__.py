"""Designing the NDVA: the objective, the genes, the GA and design comparison.

* :mod:`~ndva_study.design.objective` — Eq. (12)–(13), weights, the k_eff constraint;
* :mod:`~ndva_study.design.genes` — the four dimensionless genes and their box;
* :mod:`~ndva_study.design.ga` — the pymoo GA, its result files and run tables;
* :mod:`~ndva_study.design.comparison` — named designs side by side, the study's absorbers;
* :mod:`~ndva_study.design.cli` — ``python -m ndva_study.design``.
"""

from __future__ import annotations

from .comparison import (
    DVA,
    GA_FREE,
    GA_NDVA,
    GA_RELATIVE,
    SCALAR_KEYS,
    TABLE1_NDVA,
    DesignComparison,
    compare_designs,
    comparison_scalars,
    evaluate_table1,
    read_rejected_designs,
    reference_absorbers,
    vibration_table,
)
from .ga import (
    GAResult,
    NDVAProblem,
    read_ga_result,
    run_ga,
    run_table,
    summarise_results,
    write_ga_result,
    write_ga_summary,
    write_ga_variants,
)
from .genes import (
    GENES,
    GABounds,
    design_to_genes,
    genes_to_design,
    load_bounds,
    with_fixed_mass_ratio,
)
from .objective import (
    DESIGN_VARIABLES,
    Evaluation,
    equal_weights,
    evaluate,
    fitness,
    k_eff_constraint,
    normalised_weights,
    validate_weights,
)

__all__ = [
    "DESIGN_VARIABLES",
    "DVA",
    "GA_FREE",
    "GA_NDVA",
    "GA_RELATIVE",
    "GENES",
    "SCALAR_KEYS",
    "TABLE1_NDVA",
    "DesignComparison",
    "Evaluation",
    "GABounds",
    "GAResult",
    "NDVAProblem",
    "compare_designs",
    "comparison_scalars",
    "design_to_genes",
    "equal_weights",
    "evaluate",
    "evaluate_table1",
    "fitness",
    "genes_to_design",
    "k_eff_constraint",
    "load_bounds",
    "normalised_weights",
    "read_ga_result",
    "read_rejected_designs",
    "reference_absorbers",
    "run_ga",
    "run_table",
    "summarise_results",
    "validate_weights",
    "vibration_table",
    "with_fixed_mass_ratio",
    "write_ga_result",
    "write_ga_summary",
    "write_ga_variants",
]
