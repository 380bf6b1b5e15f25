"""The paper's mission figures, as it prints them, and which of our cells they belong to.

Valenzuela, Leiva, Ruiz-del-Solar, *Sistema de navegación de cobertura para vehículos no
holonómicos en ambientes de exterior* (the LaTeX source, section "Evaluación del sistema de
cobertura"). Three tables give missions; each cell is one run (no spread is given):

- ``tab:cuadrado-simu`` "Resultados de prueba en simulación en escenario simple en
  simulación": the simple scenario in simulation (figures fig:map_simple_1/2, a square
  section to cover), the six planners with both local planners: "RL" (the RL local
  planner) and "DWA" (move_base). Columns per local planner: C_R% [%], the real coverage
  percentage reached, and T_exec [min], the task's execution time in minutes.
- ``tab:pileta-amtc-slice``: the real world, a simple sub-section of the AMTC pool yard,
  RL only ("esta vez solo el planificador local basado en RL"), five planners (no contour
  lines). Same two columns.
- ``tab:pileta-amtc-circuit``: the real world, the circuit around the AMTC pool, six
  planners, one local planner (the table does not say which; the text used only RL from
  the real-world tests on). Same two columns.

The simulation test with an unmapped persistent obstacle (fig:obstaculo-persistente) has
no table: the paper describes it qualitatively only. Localization is AMCL in both of the
paper's systems ("El sistema de localización utilizado en ambos sistemas es AMCL").

``paper_cell`` matches only the same experiment: our ``simple`` world (a square area in
simulation) with AMCL, move_base ~ DWA and rl ~ RL, to tab:cuadrado-simu. Our ``circuit``
world is a simulated ring round a mapped fountain, not the paper's real-world circuit, and
the slice table is real-world too: those tables are kept here but matched to nothing.
"""
from __future__ import annotations

# The paper's planner names (its tables' rows) -> ours.
PLANNERS = {
    "Problema del viajero usando grillas": "grid_tsp",
    "Descomposición Boustrophedon": "boustrophedon",
    "Redes neuronales bio-inspiradas": "neural_network",
    "P. basada en colocación de sensores convexos": "convex_sensor_placement",
    "Minimización local de energía basada en grilla": "energy_functional",
    "Planificación basada en lineas de contorno": "contour_lines",
}
# The paper's local planners -> our navigation values.
LOCAL_PLANNERS = {"RL": "rl", "DWA": "move_base"}
# Its columns: (paper's column, what it is, its unit, our report.json key).
COLUMNS = (("C_R%", "real coverage percentage reached", "%", "true_coverage_percent"),
           ("T_exec", "execution time of the task", "min", "execution_time_min"))

TABLES = {
    "tab:cuadrado-simu": {
        "caption": "Resultados de prueba en simulación en escenario simple en simulación.",
        "setting": "simulation", "scenario": "simple square section (fig:map_simple_1, fig:map_simple_2)",
        "localization": "amcl",
        # (algorithm, navigation): (C_R% [%], T_exec [min])
        "cells": {
            ("grid_tsp", "rl"): (95.90, 5.24), ("grid_tsp", "move_base"): (95.07, 24.58),
            ("boustrophedon", "rl"): (90.22, 4.18), ("boustrophedon", "move_base"): (84.86, 10.15),
            ("neural_network", "rl"): (95.73, 7.01), ("neural_network", "move_base"): (94.59, 17.43),
            ("convex_sensor_placement", "rl"): (95.07, 5.21),
            ("convex_sensor_placement", "move_base"): (94.90, 24.10),
            ("energy_functional", "rl"): (94.53, 5.47), ("energy_functional", "move_base"): (93.73, 21.04),
            ("contour_lines", "rl"): (89.18, 7.58), ("contour_lines", "move_base"): (92.42, 18.50),
        },
    },
    "tab:pileta-amtc-slice": {
        "caption": "Resultados prueba sub-sección simple pileta AMTC.",
        "setting": "real world", "scenario": "simple sub-section of the AMTC pool yard (fig:slice_pileta)",
        "localization": "amcl",
        "cells": {
            ("grid_tsp", "rl"): (96.80, 4.90), ("boustrophedon", "rl"): (87.34, 3.16),
            ("neural_network", "rl"): (96.05, 5.35), ("convex_sensor_placement", "rl"): (96.72, 4.65),
            ("energy_functional", "rl"): (95.53, 4.95),
        },
    },
    "tab:pileta-amtc-circuit": {
        "caption": "Resultados prueba en circuito pileta AMTC.",
        "setting": "real world", "scenario": "circuit around the AMTC pool (fig:map_pileta)",
        "localization": "amcl",
        # the table names no local planner; the text used RL only in the real world
        "cells": {
            ("grid_tsp", "rl"): (89.87, 11.48), ("boustrophedon", "rl"): (68.41, 5.40),
            ("neural_network", "rl"): (79.20, 11.15), ("convex_sensor_placement", "rl"): (90.13, 12.06),
            ("energy_functional", "rl"): (83.74, 8.86), ("contour_lines", "rl"): (85.45, 17.26),
        },
    },
}

# Our world -> the paper's table of the same experiment (only simulation tables).
MATCHES = {"simple": "tab:cuadrado-simu"}
MATCH_NOTE = ("paper: Table tab:cuadrado-simu of the paper (its simple square scenario in simulation, "
              "AMCL, one run per cell) under our world simple with localization amcl; navigation "
              "move_base is its DWA, rl its RL local planner; C_R % is its C_R% [%], T_exec its "
              "T_exec [min]. Not matched: obstacle (the paper's obstacle test has no table), circuit "
              "(the paper's circuit, tab:pileta-amtc-circuit, and slice, tab:pileta-amtc-slice, are "
              "real-world runs; ours are simulated), fake localization (the paper used AMCL).")


def paper_cell(world: str, algorithm: str, navigation: str, localization: str) -> dict | None:
    """{"table": label, report.json key: value, ...} for a cell of ours that is the same
    experiment as a cell of the paper, else None."""
    label = MATCHES.get(world)
    if label is None:
        return None
    table = TABLES[label]
    if localization != table["localization"]:
        return None
    values = table["cells"].get((algorithm, navigation))
    if values is None:
        return None
    return {"table": label} | {key: v for (_, _, _, key), v in zip(COLUMNS, values)}
