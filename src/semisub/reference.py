"""The dissertation's published numbers (Chapter 5), for comparison in reports and tests.

Table 5.2 is read with the errata: the closed-loop entries ``−0.2234 ± i 2.4804`` and
``−0.0707 ± i 41.3070`` are digit transpositions of 2.4084 and 41.3667 (the design barely moves
the frequencies); :data:`TABLE_5_2_CLOSED_LOOP_CORRECTED` holds the corrected reading.
"""

from __future__ import annotations

CENTRE_FREQUENCY_SEGMENT_2 = 0.32181
"""Ω₂ quoted in Section 5.1 [rad/s] (Eq. 3.13 with the rounded 0.6984)."""

TABLE_5_2_OPEN_LOOP: tuple[complex, ...] = (
    0.0, -0.0270, -0.0005 + 0.2120j, 2.4084j, 14.8747j, 41.3667j, 77.7629j,
    192.3846j, 285.3756j, 341.9900j, 448.5287j,
)
TABLE_5_2_CLOSED_LOOP: tuple[complex, ...] = (
    0.0, -0.0400, -0.0850 + 0.2133j, -0.2234 + 2.4804j, -0.0707 + 14.8750j,
    -0.0707 + 41.3070j, 77.7629j, 192.3846j, 285.3756j, 341.9900j, 448.5287j,
)
TABLE_5_2_CLOSED_LOOP_CORRECTED: tuple[complex, ...] = (
    0.0, -0.0400, -0.0850 + 0.2133j, -0.2234 + 2.4084j, -0.0707 + 14.8750j,
    -0.0707 + 41.3667j, 77.7629j, 192.3846j, 285.3756j, 341.9900j, 448.5287j,
)
TABLE_5_2_OBSERVER: tuple[complex, ...] = (
    0.0, -0.0274, -0.0162 + 0.0624j, -0.3356 + 2.8894j, -1.5806 + 12.8703j,
    -0.5981 + 40.8849j, 77.7628j, 192.3846j, 285.3756j, 341.9900j, 448.5287j,
)
"""Table 5.2, one entry per mode (complex pairs by their Im > 0 member), in row order."""

CLAIM_RMS_REDUCTION = 0.50
"""Section 5.3: controlled responses 'about 50 % smaller' than uncontrolled."""

CLAIM_ESTIMATE_ERROR = 0.10
"""Section 5.3: RMS(measured − estimated velocity) 'around 10 %' of RMS(measured) after 120 s."""
