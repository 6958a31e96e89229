"""The figures: each plot function draws on a matplotlib Figure of its own (no global pyplot
state) and returns it, saved if a path is given.

- :mod:`~rocking.plots.base`: figures, saving, the resolution and shared decorations;
- :mod:`~rocking.plots.ground`: records and wavelet fits (Fig. 4);
- :mod:`~rocking.plots.spectra`: rocking spectra and record-versus-wavelet comparisons;
- :mod:`~rocking.plots.maps`: demand maps, bin statistics, probabilities and exceedance;
- :mod:`~rocking.plots.paper`: the remaining figures of the paper.
"""
