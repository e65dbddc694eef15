"""The benchmarks' CSV of dict rows, written whole or not at all."""
import csv
import os


def writeRows(path, columns, rows):
    """Writes rows (dicts) under the header columns to path ('' where a row lacks a column), through
    a temporary file replaced at the end, so that an interrupted run leaves the last full CSV.

    >>> writeRows('build/bench/x.csv', ['n', 'us'], [{'n': 1000, 'us': 2.4}])
    """
    with open(path + '.tmp', 'w', newline='') as f:
        w = csv.DictWriter(f, columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, '') for k in columns})
    os.replace(path + '.tmp', path)
