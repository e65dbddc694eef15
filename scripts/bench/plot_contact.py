#!/usr/bin/python3
"""Run time against error for the PE-PE contact benchmark (bench_contact's CSV).

    /usr/bin/python3 scripts/bench/plot_contact.py [csv = build/bench/contact.csv] [png = build/bench/contact.png]

One point per (algorithm, tolerance, shape class, start): median time per pair [ns] against the largest
depth error relative to the least semi-axis; errors below 1e-16 are drawn at 1e-16 (at or under rounding).
Vertical lines: the sphere-sphere yardstick and the 20x / 100x targets. Separated rows (no error: the
search stops at the first separating plane) go in a second panel, time only. The -dem starts turn the
normal as far as one step of the engine benchmark turns it (scenario::demTurn).
"""
import csv
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else 'build/bench/contact.csv'
    dst = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(src) or '.', 'contact.png')
    with open(src) as f:
        rows = list(csv.DictReader(f))
    sphere = {r['start']: float(r['median_ns']) for r in rows if r['algorithm'] == 'sphere-sphere'}
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={'width_ratios': [2, 1]})
    markers = {'warm': 'o', 'cold': 's', 'warm-dem': '^'}
    colours = {'newton': 'tab:blue', 'newton-raphson': 'tab:red'}
    sizes = {'1e-06': 20, '1e-09': 40, '1e-12': 70}
    seen = set()
    for r in rows:
        if r['algorithm'] == 'sphere-sphere' or r['start'] not in markers or not r['median_ns'] or r['median_ns'] == 'nan':
            continue
        t, e = float(r['median_ns']), float(r['max_depth_err'])
        if not math.isfinite(t) or not math.isfinite(e):
            continue
        label = '%s %s' % (r['algorithm'], r['start'])
        ax.scatter(t, max(e, 1e-16), marker=markers[r['start']], s=sizes.get(r['tolerance'], 30),
                   c=colours.get(r['algorithm'], 'k'), alpha=0.6, edgecolors='k', linewidths=0.3,
                   label=None if label in seen else label)
        seen.add(label)
    if 'contact' in sphere:
        for k, style in ((1, '-'), (20, '--'), (100, ':')):
            ax.axvline(k * sphere['contact'], color='grey', ls=style, lw=1)
            ax.text(k * sphere['contact'], 1e-2, ' sphere' if k == 1 else ' %dx' % k, color='grey', fontsize=8)
    ax.set_xscale('log')
    ax.set_yscale('log')
    ax.set_xlabel('median time per pair [ns]')
    ax.set_ylabel('max depth error / least semi-axis')
    ax.set_title('PE-PE contact: time vs error (marker size = tolerance 1e-6, 1e-9, 1e-12)')
    ax.legend(fontsize=8, loc='upper right')
    ax.grid(True, which='both', alpha=0.2)

    sep = [r for r in rows if r['start'] in ('separated', 'separated-dem') and r['algorithm'] != 'sphere-sphere'
           and r['tolerance'] == '1e-12']
    labels = ['%s%s\n%s' % (r['algorithm'].replace('newton-raphson', 'NR'), ' dem' if r['start'].endswith('-dem') else '',
                            r['shape_class']) for r in sep]
    ax2.barh(range(len(sep)), [float(r['median_ns']) for r in sep],
             color=['tab:cyan' if r['start'].endswith('-dem') else colours.get(r['algorithm'], 'k') for r in sep])
    ax2.set_yticks(range(len(sep)))
    ax2.set_yticklabels(labels, fontsize=6)
    ax2.set_xscale('log')
    for key, style in (('separated', '-'), ('contact', '--')):
        if key in sphere:
            ax2.axvline(sphere[key], color='grey', ls=style, lw=1, label='sphere-sphere %s' % key)
    ax2.set_xlabel('median rejection time, separated pairs, tol 1e-12 [ns]')
    ax2.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(dst) or '.', exist_ok=True)
    fig.savefig(dst, dpi=120)
    print('wrote', dst)


if __name__ == '__main__':
    main()
