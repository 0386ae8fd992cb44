-- Validation (e): the visco-plastic wall slip of Murata and Suzuki (paper Eq. 18) in a plane
-- channel, 2D, periodic in x, driven by a body force f.
--
--   sccflow scripts/validation/slip_channel.lua                  -- both cases, n = 20 across
--   sccflow scripts/validation/slip_channel.lua --set n=40 --set eta_s=50
--
-- Newtonian fluid (rho = 1000 kg/m^3, eta = 1 Pa s) between walls at y = 0 and y = H = 0.02 m,
-- f = 0.2 m/s^2, no gravity. Whatever happens at the walls, the force balance fixes the wall
-- shear stress: tau_w = rho f H / 2 = 2 Pa. The wall law is tau_s = tau_sy + eta_s v_s when the
-- fluid slips (tau_w > tau_sy), else no slip. Analytic steady solution:
--   v_s = (tau_w - tau_sy) / eta_s  if tau_w > tau_sy, else 0,
--   u(y) = v_s + f / (2 nu) y (H - y).
-- Case "slip":  tau_sy = 1 Pa, eta_s = 100 Pa s/m  -> v_s = 0.01 m/s (as fast as the centre-line
--               excess of the no-slip profile);
-- Case "stick": tau_sy = 3 Pa > tau_w              -> v_s = 0.
-- Run to t = 3 H^2 / nu.
-- Measured slip velocity v_s,sim: the mean velocity of the first fluid row at each wall
-- (y < l0 or y > H - l0). That is the velocity the engine puts into Eq. 18 (it applies the slip
-- stress to the fluid particles next to a Murata wall, with their own tangential velocity), so
-- this checks the law itself. Printed too: the bulk offset, the least-squares shift of all the
-- particle velocities from the no-slip parabola (mean(u_i - f/(2 nu) y_i (H - y_i))), and the
-- profile L2 error against the analytic solution; they differ from the row measure because the
-- first row (at l0/2 from the wall) carries v_s itself instead of v_s + u(l0/2).
-- Bounds: slip case |v_s,sim - v_s| / v_s < 5 %; stick case |v_s,sim| / u_centre < 1 %
-- (u_centre = f H^2 / (8 nu) = 0.01 m/s); profile L2 error < 5 % (a sanity bound).

local scc = require "scc"
local V = require "scc.validation"

local H, rho, eta = 0.02, 1000, 1.0
local nu = eta / rho
local f = 0.2
local n = scc.param("n", 20)
local t_end = scc.param("t_end", 3 * H * H / nu)
local dt_max = scc.param("dt_max", 2e-3)
local tau_w = rho * f * H / 2
local u_c = f * H * H / (8 * nu)
local only = scc.param("case", "both")

local cases = {
  { name = "slip", tau_sy = scc.param("tau_sy", 1.0), eta_s = scc.param("eta_s", 100) },
  { name = "stick", tau_sy = scc.param("tau_sy_stick", 3.0), eta_s = scc.param("eta_s", 100) },
}

V.header(string.format("Murata slip channel: H = %g m, eta = %g Pa s, f = %g m/s^2, tau_w = %g Pa, n = %d, t_end = %g s",
  H, eta, f, tau_w, n, t_end))

for _, c in ipairs(cases) do
  if only == "both" or only == c.name then
    local vs = tau_w > c.tau_sy and (tau_w - c.tau_sy) / c.eta_s or 0
    local function analytic(y) return vs + f / (2 * nu) * y * (H - y) end
    local clock = V.clock()
    local scene, info = V.channel{ scc = scc, height = H, ny = n, body_force = { f, 0 }, dt_max = dt_max,
      slip = { tau_sy = c.tau_sy, eta_s = c.eta_s },
      material = { name = "fluid", density = rho, model = "newtonian", viscosity = eta } }
    local res = scene:run{ t_end = t_end, progress = false }
    local ys, vx, rows = V.profile(scene, info)
    local off, e2, n2, row, nrow = 0, 0, 0, 0, 0
    for i = 1, #ys do
      if ys[i] < info.l0 or ys[i] > H - info.l0 then row, nrow = row + vx[i], nrow + 1 end
      off = off + (vx[i] - f / (2 * nu) * ys[i] * (H - ys[i]))
      local ua = analytic(ys[i])
      e2, n2 = e2 + (vx[i] - ua) ^ 2, n2 + ua ^ 2
    end
    local vs_bulk = off / #ys
    local vs_sim = row / nrow
    local l2 = math.sqrt(e2 / n2)
    local wall = clock()
    local err, what
    if vs > 0 then
      err = math.abs(vs_sim - vs) / vs
      what = "relative slip-velocity error |v_s,sim - v_s| / v_s"
    else
      err = math.abs(vs_sim) / u_c
      what = "sticking: |v_s,sim| / u_centre"
    end
    print(string.format("case %s: tau_sy = %g Pa, eta_s = %g Pa s/m, tau_w = %g Pa (%s tau_sy): %d steps, dt = %.3g s",
      c.name, c.tau_sy, c.eta_s, tau_w, tau_w > c.tau_sy and ">" or "<=", res.steps, res.time / res.steps))
    print("     y [m]      u_sim [m/s]   u_exact [m/s]")
    for j = 1, n, (n > 20 and n // 10 or 1) do
      local y = (j - 0.5) * info.l0
      print(string.format("  %9.5f   %11.6f   %11.6f", y, rows[j], analytic(y)))
    end
    print(string.format("slip velocity (first fluid row): measured %.6f m/s, analytic (tau_w - tau_sy)/eta_s = %.6f m/s; %s = %.3f %%",
      vs_sim, vs, what, 100 * err))
    print(string.format("bulk offset from the no-slip parabola: %.6f m/s (%.2f %% of u_centre)", vs_bulk, 100 * vs_bulk / u_c))
    print(string.format("profile L2 error %.3f %%   (wall time %.1f s)", 100 * l2, wall))
    V.record{ case = "slip_" .. c.name, resolution = n, dt = res.time / res.steps, error = err, wall_time_s = wall }
    V.check(c.name .. ": " .. what, err, vs > 0 and scc.param("bound_slip", 0.05) or scc.param("bound_stick", 0.01))
    V.check(c.name .. ": profile L2 error", l2, scc.param("bound_l2", 0.05))
    scene:close()
  end
end
V.finish("slip_channel")
