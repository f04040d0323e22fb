"""`formation compare`: PID, FC and AFFC flown and compared, on one scenario or over a held-out family."""
