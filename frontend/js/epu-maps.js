// EPU maps like the paper's Figures 4-6: thrust and drag torque against rotor speed,
// thrust and efficiency against electrical power. Curves from the setup's fitted
// quadratics (coefficients [x2, x1, x0], SI); markers from measured points when the
// setup was imported from a thrust stand (GET /epu-setups/{id}/maps).
import {axes, chartBox, line, plot} from './charts.js';
import {h} from './dom.js';

const SAMPLES = 80;

const polyval = ([a, b, c], x) => (a * x + b) * x + c;

function range(low, high, count = SAMPLES) {
  return Array.from({length: count}, (_, i) => low + ((high - low) * i) / (count - 1));
}

/** The smallest positive x with polyval(coefficients, x) = target, else null. */
function solve([a, b, c], target) {
  const c0 = c - target;
  if (Math.abs(a) < 1e-15) return b ? -c0 / b : null;
  const disc = b * b - 4 * a * c0;
  if (disc < 0) return null;
  const roots = [(-b - Math.sqrt(disc)) / (2 * a), (-b + Math.sqrt(disc)) / (2 * a)].filter((x) => x > 0);
  return roots.length ? Math.min(...roots) : null;
}

function measured(x, y, name = 'measured') {
  return {type: 'scatter', mode: 'markers', x, y, name, marker: {size: 6, color: '#d9480f'}};
}

/** Draw the maps of `setup` into `container` (attached); `maps` is the /maps answer
 * (null for setups without measured points). */
export function drawEpuMaps(container, setup, maps) {
  if (!setup.thrust_omega) {
    container.append(h('p', {class: 'hint'}, 'This setup is not characterised (no fitted thrust, ' +
      'torque or power maps); import a thrust-stand CSV to characterise an EPU.'));
    return;
  }
  const omegaMax = setup.omega_max_rad_s ?? solve(setup.thrust_omega, setup.max_thrust_n ?? 100) ?? 400;
  const omega = range(0, omegaMax);
  const points = maps?.throttle;
  const chart = (title, fit, data, xTitle, yTitle) => {
    const figure = chartBox(title);
    container.append(figure);
    plot(figure.chart, [fit, data].filter(Boolean), axes(xTitle, yTitle));
  };
  const fit = (x, coefficients, source) =>
    line(x, x.map((v) => polyval(coefficients, v)), `fit${source ? ` (${source})` : ''}`);

  chart('Thrust against rotor speed', fit(omega, setup.thrust_omega, setup.sources?.thrust_omega),
    points && measured(points.omega_rad_s, points.thrust_n), 'ω (rad/s)', 'thrust (N)');
  if (setup.torque_omega) {
    chart('Drag torque against rotor speed', fit(omega, setup.torque_omega, setup.sources?.torque_omega),
      points && measured(points.omega_rad_s, points.torque_nm), 'ω (rad/s)', 'torque (N·m)');
  }
  if (setup.thrust_power) {
    const thrustMax = setup.max_thrust_n ?? polyval(setup.thrust_omega, omegaMax);
    const powerMax = solve(setup.thrust_power, thrustMax) ?? 2000;
    const power = range(powerMax / SAMPLES, powerMax);
    const thrust = fit(power, setup.thrust_power, setup.sources?.thrust_power);
    chart('Thrust against electrical power', thrust,
      points && measured(points.power_w, points.thrust_n), 'P (W)', 'thrust (N)');
    chart('Efficiency against electrical power',
      line(power, thrust.y.map((t, i) => t / power[i]), 'fit: T(P) / P'),
      maps?.efficiency && measured(maps.efficiency.power_w, maps.efficiency.efficiency_n_per_w),
      'P (W)', 'efficiency (N/W)');
  }
}
