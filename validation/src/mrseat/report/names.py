"""The strategies, trainers and figures the report refers to by name."""

from __future__ import annotations

#: The strategies the paper's tables and this report's statements are about, by their item
#: names in the FMU's `strategy` enumeration (the contract; codes and labels come from the
#: modelDescription, and `load_sweep` refuses a catalogue that lacks one of these names).
ANFIS, CSA, ICSA = "adrc_anfis", "adrc_csa_anfis", "adrc_icsa_anfis"
ADRC = (ANFIS, CSA, ICSA)  # the paper's Table 4 columns, in its order
EXACT, SKYHOOK = "adrc_exact", "skyhook"
SH_ADD = "sh_add"  # the best anchor law: the baseline a model-based law must beat
PASSIVE = ("passive_soft", "passive_constant")  # listed before the best passive current
NAMED = (*PASSIVE, SKYHOOK, SH_ADD, *ADRC, EXACT)
#: The controller settings (enumeration item names) under which a run is the paper's method;
#: a run that sets no other parameter and has no sensor noise is compared with the paper.
PAPER_SETTINGS = {"preset": "paper", "sensors": "ideal"}
BEST_PASSIVE = "best passive"
#: Trainers: (model file stem, label, name in table2.json).
TRAINERS = (
    ("anfis", "ANFIS", "hybrid"),
    ("csa_anfis", "CSA-ANFIS", "csa"),
    ("icsa_anfis", "ICSA-ANFIS", "icsa"),
)
#: Paper figure numbers of the time series, keyed (speed, shock).
SERIES_FIGURES = {(1.0, False): 16, (2.0, False): 17, (1.0, True): 18, (2.0, True): 19}
SERIES_WINDOW = 10.0  # s of a time series shown
REPORT_MD, REPORT_HTML, FIGURES_DIR = "report.md", "report.html", "figures"
