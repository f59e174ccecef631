"""Results: tables, datasets, figures and reports."""
