"""Analysis of a finished study: measures, statistics, tables, figures, claims."""
