"""The 4 × 4 scatter diagram of examples/site.toml, from a published joint (Hs, Tp) model.

Northern North Sea, 1973–1999 hindcast and measurements (Johannessen, Meling & Haver 2001,
"Joint distribution for wind and waves in the northern North Sea", ISOPE, the Hs–Tp part as
quoted in the OMAE 2019 environmental-contour benchmark, Haselsteiner et al., and in
DNV-RP-C205 §3.6):

* Hs: three-parameter Weibull, scale 2.259 m, shape 1.285, location 0.701 m;
* Tp | Hs: log-normal, mean of ln Tp = 1.069 + 0.898 Hs^0.243, standard deviation
  0.025 + 0.263 exp(−0.148 Hs).

Each bin's probability is the model's integral over it (Hs bins 0.7–2, 2–4, 4–6, 6–8 m, Tp bins
4.5–7.5, 7.5–10.5, 10.5–13.5, 13.5–16.5 s); the representative sea state is the bin centre
(Hs 1.35 … 7 m, Tp 6 … 15 s).  The states outside the 16 bins (2.0 % of the time) are left out
and the rest renormalised by the sweep.  Run it to reproduce the table (prints TOML).
"""

import numpy as np
from scipy import integrate, stats

HS_EDGES = [0.701, 2.0, 4.0, 6.0, 8.0]
TP_EDGES = [4.5, 7.5, 10.5, 13.5, 16.5]


def pdf(tp: float, hs: float) -> float:
    f_h = stats.weibull_min.pdf(hs, 1.285, loc=0.701, scale=2.259)
    mu = 1.069 + 0.898 * hs**0.243
    sigma = 0.025 + 0.263 * np.exp(-0.148 * hs)
    return f_h * stats.lognorm.pdf(tp, sigma, scale=np.exp(mu))


if __name__ == "__main__":
    p = np.array([[integrate.dblquad(pdf, h0, h1, t0, t1)[0] for t0, t1 in zip(TP_EDGES, TP_EDGES[1:])]
                  for h0, h1 in zip(HS_EDGES, HS_EDGES[1:])])
    hs = [round((a + b) / 2, 2) for a, b in zip(HS_EDGES, HS_EDGES[1:])]
    tp = [(a + b) / 2 for a, b in zip(TP_EDGES, TP_EDGES[1:])]
    print(f"hs = {hs}\ntp = {tp}\nprobability = [")
    for row in p:
        print("    [" + ", ".join(f"{v:.5f}" for v in row) + "],")
    print(f"]  # sum {p.sum():.4f}")
