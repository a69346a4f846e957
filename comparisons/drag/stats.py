"""Statistics of the drag suite: block errors, autocorrelation, realisations, fits.

Pure functions over numbers (no runs, no case names), each tested on constructed data.
"""

import numpy as np
from scipy.optimize import curve_fit

BLOCKS = 10  # block averaging of a force history for the error of its mean
AUTOCORRELATION_WINDOW = 5.0  # Sokal's automatic window: sum rho(t) up to the first M >= 5 tau


def block_mean_error(series, blocks=BLOCKS):
    """(mean, standard error of the mean from ``blocks`` contiguous block means)."""
    series = np.asarray(series, dtype=float)
    means = np.array([b.mean() for b in np.array_split(series, blocks) if len(b)])
    if len(means) < 2:
        return float(series.mean()) if len(series) else float("nan"), float("nan")
    return float(series.mean()), float(means.std(ddof=1) / np.sqrt(len(means)))


def integrated_autocorrelation_time(series):
    """tau_int = 1/2 + sum_{t=1}^{M} rho(t) in samples (so the variance of the mean is
    2 tau_int sigma^2 / N), with Sokal's automatic window: the smallest M >= 5 tau_int(M)
    (Sokal 1997, "Monte Carlo methods in statistical mechanics", sec. 3). nan for fewer than
    4 samples or a constant series; nan also when no window closes inside the series (it is
    then too short to say)."""
    x = np.asarray(series, dtype=float)
    n = len(x)
    if n < 4:
        return float("nan")
    x = x - x.mean()
    variance = float(np.dot(x, x)) / n
    if variance == 0.0:
        return float("nan")
    size = 1 << (2 * n - 1).bit_length()
    spectrum = np.fft.rfft(x, size)
    rho = np.fft.irfft(spectrum * np.conj(spectrum), size)[:n] / (variance * n)
    tau = 0.5
    for lag in range(1, n):
        tau += rho[lag]
        if lag >= AUTOCORRELATION_WINDOW * tau:
            return float(tau)
    return float("nan")


def realisation_mean(values, errors, pooled_relative=float("nan")):
    """(mean, its standard error, n, the scatter of one realisation). The scatter of one
    realisation is the pooled relative scatter times the mean when one is known (it has many
    more degrees of freedom than one model's few seeds), else the rms of the runs' own errors;
    the mean's error is that scatter over sqrt(n)."""
    values = np.asarray(values, dtype=float)
    mean = float(values.mean())
    if np.isfinite(pooled_relative):
        scatter = pooled_relative * abs(mean)
    else:
        scatter = float(np.sqrt(np.mean(np.square(errors))))
    return mean, scatter / np.sqrt(len(values)), len(values), scatter


def pooled_relative_scatter(groups):
    """(relative standard deviation of one realisation, degrees of freedom) pooled over groups
    of realisations of one model each (``groups``: iterables of values); groups of one add
    nothing. (nan, 0) when no group has two."""
    squares, dof = 0.0, 0
    for values in groups:
        values = np.asarray(list(values), dtype=float)
        if len(values) > 1:
            squares += float(np.sum((values / values.mean() - 1.0) ** 2))
            dof += len(values) - 1
    return (float(np.sqrt(squares / dof)), dof) if dof else (float("nan"), 0)


def excess_scatter(scatter, block):
    """The part of a realisation scatter beyond the block noise it already holds (relative):
    sqrt(max(0, scatter^2 - block^2)); nan when there are no realisations."""
    if not np.isfinite(scatter):
        return float("nan")
    return float(np.sqrt(max(0.0, scatter ** 2 - block ** 2)))


def significance(a, a_error, b, b_error):
    """(a - b) in standard errors of the difference (+-inf for a difference without error,
    nan for none)."""
    error = float(np.hypot(a_error, b_error))
    if error > 0:
        return (a - b) / error
    return float("nan") if a == b else float(np.copysign(np.inf, a - b))


def fit_power_law_coefficient(x, y, error, exponent):
    """Fit y = a x^exponent: (a, error), the points' errors taken as absolute and the error
    scaled up by sqrt(chi^2/dof) when the model misfits them (the PDG scale factor, never
    down); (nan, nan) for fewer than two points."""
    x, y, error = (np.asarray(v, dtype=float) for v in (x, y, error))
    if len(x) < 2:
        return float("nan"), float("nan")
    sigma = np.where(error > 0, error, np.nan)
    sigma = np.where(np.isfinite(sigma), sigma, np.nanmax(np.r_[sigma, 1e-3]))
    model = lambda m, a: a * m ** exponent  # noqa: E731
    best, cov = curve_fit(model, x, y, p0=[float(np.median(y / x ** exponent))], sigma=sigma,
                          absolute_sigma=True)
    chi2 = float(np.sum(((y - model(x, best[0])) / sigma) ** 2))
    dof = max(len(x) - 1, 1)
    return float(best[0]), float(np.sqrt(cov[0, 0]) * max(1.0, np.sqrt(chi2 / dof)))


def log_log_slope(x, y, relative_error):
    """Weighted least-squares slope of ln y on ln x with its error, scaled up by
    sqrt(chi^2/dof) when above 1; (nan, nan) for fewer than three points."""
    x, y, sigma = (np.asarray(v, dtype=float) for v in (x, y, relative_error))
    if len(x) < 3:
        return float("nan"), float("nan")
    lx, ly = np.log(x), np.log(y)
    (slope, intercept), cov = np.polyfit(lx, ly, 1, w=1.0 / sigma, cov="unscaled")
    chi2 = float(np.sum(((ly - slope * lx - intercept) / sigma) ** 2))
    return float(slope), float(np.sqrt(cov[0, 0]) * max(1.0, np.sqrt(chi2 / (len(x) - 2))))


def linear_slope_with_error(x, y, relative_error, derivative):
    """The unweighted least-squares slope of ``y`` on ``x`` and its 1-sigma error, given each
    point's relative error on an underlying quantity q and d y / d ln q (``derivative``),
    propagated linearly."""
    x = np.asarray(x, dtype=float)
    weights = (x - x.mean()) / np.sum((x - x.mean()) ** 2)
    slope = float(weights @ np.asarray(y, dtype=float))
    error = float(np.sqrt(np.sum((weights * np.asarray(derivative) * relative_error) ** 2)))
    return slope, error
