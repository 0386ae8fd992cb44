-- Validation (h): the drag of a rebar, 2D: creeping flow through a periodic square array of bars
-- (one bar, scene:rebars, in a cell periodic in x and y), driven by a body force, against the
-- drag of a square array of cylinders (Hasimoto 1959; Sangani and Acrivos 1982, Int. J.
-- Multiphase Flow 8, 193-206; their Table 1 gives F / (eta U) = 15.56 at c = 0.05, the formula
-- 15.55):
--
--   F / (eta U) = 4 pi / (-0.5 ln c - 0.738 + c - 0.887 c^2 + 2.038 c^3),  c = pi R^2 / L^2,
--
-- F the drag per unit length of one bar, U the mean (superficial) velocity over the cell,
-- U = sum u_i l0^2 / L^2. The cell's force balance gives F = rho f L^2 (the body force stands for
-- the mean pressure gradient G = rho f, which acts on the whole cell; with rho f times the
-- fluid's area F changes by the factor 1 - c, 0.05 %).
--
--   sccflow scripts/validation/cylinder_drag.lua                 -- d/l0 = 0.4, 1 and 2
--   sccflow scripts/validation/cylinder_drag.lua --set n=1       -- one resolution, d/l0 = n
--   sccflow scripts/validation/cylinder_drag.lua --set offset=0  -- bar on a lattice corner
--
-- Cell L = 0.4 m, bar d = 10 mm (the L-box's), c = 4.9e-4: F / (eta U) = 4.090. d/l0 = 0.4,
-- 1, 2 are l0 = 25, 10, 5 mm (16, 40, 80 particles across the cell). Fluid: rho = 1000 kg/m^3,
-- eta = 200 Pa s, f chosen for U of about 1 mm/s: Re = rho U d / eta = 5e-5. The mean flow
-- settles as exp(-t eta K / (rho L^2)) (time constant 0.2 s); t_end = 2 s, dt = 0.01 s; U is the
-- last step's, and its change over the last 20 % of the run is checked (< 1 %). The bar sits at
-- (L/2 + offset l0, L/2 + offset l0) (offset 0.3 by default: off the lattice's symmetry points,
-- as the L-box bars are). The pressure predictor is not limited (predictor_limit = 1e9): its
-- default limit, 2 rho |g + f|, is meant for a case under gravity and here, with no gravity and a
-- small f, would turn it off (the plain projection's splitting error at dt nu / l0^2 = 20 then
-- takes half the drag, docs/validation.md).
--
-- Printed and checked at each resolution: the drag error (K_sim - K) / K (bound `bound`, 15 %);
-- and, at d/l0 >= 1, the two halves of the near field that carry the drag: the slope A of the
-- ring-mean velocity against ln(rho) (the viscous half, A = F / (4 pi eta); within 10 %) and the
-- pressure dipole B (the pressure half, B = -F / (2 pi); within 15 %).

local scc = require "scc"
local V = require "scc.validation"
local g = scc.geometry

local L, d = scc.param("L", 0.4), 0.010
local R = d / 2
local rho, eta = 1000, scc.param("eta", 200.0)
local t_end = scc.param("t_end", 2.0)
local dt_max = scc.param("dt_max", 0.01)
local offset = scc.param("offset", 0.3)
local bound = scc.param("bound", 0.15)

local c = math.pi * R * R / (L * L)
local K = 4 * math.pi / (-0.5 * math.log(c) - 0.738 + c - 0.887 * c ^ 2 + 2.038 * c ^ 3)
local f = 1e-3 * eta * K / (rho * L * L)   -- m/s^2, for U = 1 mm/s

V.header(string.format("Cylinder drag: periodic square array, L = %g m, d = %g m, c = %.5f, eta = %g Pa s; " ..
  "Sangani-Acrivos F/(eta U) = %.4f", L, d, c, eta, K))

local function run(n)
  local clock = V.clock()
  local l0 = d / n
  local cells = math.floor(L / l0 + 0.5)
  if math.abs(cells * l0 - L) > 1e-9 then error(string.format("cylinder_drag: L = %g m is not a multiple of l0 = %g m", L, l0)) end
  local scene = scc.scene{ dim = 2, spacing = l0, gravity = { 0, 0 }, body_force = { f, 0 },
                           periodic = { x = { 0, L }, y = { 0, L } }, dt_max = dt_max,
                           incremental_pressure = scc.param("incremental", 1) ~= 0,
                           predictor_limit = scc.param("predictor_limit", 1e9),
                           threads = scc.param("threads", 1) }
  local x0 = L / 2 + offset * l0
  local bar = g.bar{ center = { x0, x0 }, radius = R }
  local w = scene:rebars(bar, { name = "bar" })
  scene:material{ name = "fluid", density = rho, model = "newtonian", viscosity = eta }
  local nf = scene:fill(g.box{ min = { 0, 0 }, max = { L, L } }, "fluid", { bars = bar })
  local samples, history, next_print = {}, {}, 0
  local function mean_u()
    local vx = scene:field("vx", "fluid")
    local s = 0
    for i = 1, #vx do s = s + vx[i] end
    return s * l0 * l0 / (L * L)
  end
  scene:run{ t_end = t_end, progress = false, on_step = function(info)
    if info.time >= next_print - 1e-9 then
      history[#history + 1] = string.format("%.2f s: %.4g", info.time, mean_u())
      next_print = next_print + t_end / 10
    end
    if info.time >= 0.8 * t_end then samples[#samples + 1] = mean_u() end
    return true
  end }
  print("  U(t) [m/s]: " .. table.concat(history, ", "))
  -- The pressure dipole round the bar: least squares of p = p0 + B (x - x0) / r^2 over the fluid
  -- within 1.5 .. 4 l0 + R of the axis; the Stokeslet's (the bar pushes the fluid by -F along x)
  -- is B = -F / (2 pi), which carries half the drag (the pressure's share; the viscous stress
  -- the other half).
  local pos, pr = scene:field("position", "fluid"), scene:field("pressure", "fluid")
  local S = { { 0, 0 }, { 0, 0 } }
  local bvec = { 0, 0 }
  for i = 1, #pos do
    local dx, dy = pos[i][1] - x0, pos[i][2] - x0
    local r = math.sqrt(dx * dx + dy * dy)
    if r > R + 1.5 * l0 and r < R + 4 * l0 then
      local phi = { 1, dx / (r * r) }
      for a = 1, 2 do
        bvec[a] = bvec[a] + phi[a] * pr[i]
        for b = 1, 2 do S[a][b] = S[a][b] + phi[a] * phi[b] end
      end
    end
  end
  -- The near field: the mean velocity over rings round the axis against the Stokes solution's
  -- circle mean u_b + A ln(rho / R), A = F / (4 pi eta): the slope A_sim from the rings' means.
  -- One pass over the rings serves this mean and the modes below (ur, ut: 2 <u_r cos>, -2 <u_theta sin>;
  -- rs: the sum of the radii, for each ring's mean radius).
  local vx, vy = scene:field("vx", "fluid"), scene:field("vy", "fluid")
  local ring, cnt, ur, ut, rs = {}, {}, {}, {}, {}
  for k = 1, 6 do ring[k], cnt[k], ur[k], ut[k], rs[k] = 0, 0, 0, 0, 0 end
  for i = 1, #pos do
    local dx, dy = pos[i][1] - x0, pos[i][2] - x0
    local r = math.sqrt(dx * dx + dy * dy)
    local k = math.floor((r - R) / l0 + 0.5)
    if k >= 1 and k <= 6 then
      local c, sn = dx / r, dy / r
      ring[k], cnt[k], rs[k] = ring[k] + vx[i], cnt[k] + 1, rs[k] + r
      ur[k] = ur[k] + 2 * (vx[i] * c + vy[i] * sn) * c
      ut[k] = ut[k] - 2 * (-vx[i] * sn + vy[i] * c) * sn
    end
  end
  local rings = {}
  for k = 1, 6 do
    if cnt[k] > 0 then
      ring[k] = ring[k] / cnt[k]
      rings[#rings + 1] = string.format("%.2f l0: %.4g", R / l0 + k, ring[k])
    end
  end
  print("  ring means of u_x [m/s] at rho = R + k l0: " .. table.concat(rings, ", "))
  local slope = 0 / 0
  if cnt[1] > 0 and cnt[5] > 0 then
    local A_sim = (ring[5] - ring[1]) / math.log((R + 5 * l0) / (R + l0))
    slope = A_sim / (rho * f * L * L / (4 * math.pi * eta))
    print(string.format("  near-field slope A = %.4g m/s against F / (4 pi eta) = %.4g: ratio %.3f", A_sim,
      rho * f * L * L / (4 * math.pi * eta), slope))
  end
  -- The near field mode by mode: Stokes flow past a no-slip cylinder, stream function
  -- psi = A sin(theta) (rho ln(rho/R) - rho/2 + R^2/(2 rho)), gives
  --   u_r = A cos(theta) (ln(rho/R) - 1/2 + R^2/(2 rho^2)),  u_theta = -A sin(theta) (ln(rho/R) + 1/2 - R^2/(2 rho^2)),
  -- both zero at rho = R (u_r to second order: the bar is impermeable). Per ring, the simulated
  -- cos(theta) mode of u_r and sin(theta) mode of -u_theta (2 <u cos>, 2 <u sin>) are printed
  -- beside these with the exact A: the radial one shows how much fluid crosses the hole's edge.
  do
    local A_ex = rho * f * L * L / (4 * math.pi * eta)
    local lines = {}
    for k = 1, 4 do
      local m = cnt[k]
      if m > 0 then
        local rr = rs[k] / m
        local lg = math.log(rr / R)
        lines[#lines + 1] = string.format("    rho = %.2f l0 (%d particles): u_r mode %.3g (Stokes %.3g), u_theta mode %.3g (Stokes %.3g) mm/s",
          rr / l0, m, 1e3 * ur[k] / m, 1e3 * A_ex * (lg - 0.5 + R * R / (2 * rr * rr)),
          1e3 * ut[k] / m, 1e3 * A_ex * (lg + 0.5 - R * R / (2 * rr * rr)))
      end
    end
    print("  near-field modes (Stokes: the inner solution with the exact A, zero at the bar's surface):")
    print(table.concat(lines, "\n"))
  end
  local det = S[1][1] * S[2][2] - S[1][2] * S[2][1]
  local B = det ~= 0 and (S[1][1] * bvec[2] - S[2][1] * bvec[1]) / det or 0 / 0
  local half = #samples // 2
  local U1, U2 = 0, 0
  for i = 1, half do U1 = U1 + samples[i] / half end
  for i = half + 1, #samples do U2 = U2 + samples[i] / (#samples - half) end
  local U = samples[#samples]  -- the last step's
  local F = rho * f * L * L
  local K_sim = F / (eta * U)
  local err = math.abs(K_sim - K) / K
  local drift = math.abs(U2 - U1) / math.abs(U2)
  print(string.format("d/l0 = %.3g (l0 = %g m, %d x %d cells): %d fluid, %d bar particles, %d steps",
    n, l0, cells, cells, nf, w.particles, scene:steps()))
  print(string.format("  U = %.5g m/s (change over the last 20 %% of the run %.2g %%), F = %.5g N/m", U, 100 * drift, F))
  print(string.format("  pressure dipole B = %.4g N/m against the Stokeslet's -F / (2 pi) = %.4g: ratio %.3f",
    B, -F / (2 * math.pi), B / (-F / (2 * math.pi))))
  print(string.format("  F/(eta U) = %.4f against %.4f: error %+.2f %%  (wall %.1f s)", K_sim, K,
    100 * (K_sim - K) / K, clock()))
  V.record{ case = "cylinder_drag", resolution = n, dt = scene:time() / scene:steps(), error = err, wall_time_s = clock() }
  scene:close()
  return (K_sim - K) / K, drift, slope, B / (-F / (2 * math.pi))
end

local list = scc.param("n", 0) > 0 and { scc.param("n", 0) } or { 0.4, 1, 2 }
local errs, drifts, slopes, dipoles = {}, {}, {}, {}
for i, n in ipairs(list) do errs[i], drifts[i], slopes[i], dipoles[i] = run(n) end
print("  d/l0    drag error (K_sim - K) / K   slope A / A_exact   dipole B / B_exact")
for i, n in ipairs(list) do
  print(string.format("  %5.2g   %+.2f %%                      %.3f               %.3f", n, 100 * errs[i], slopes[i], dipoles[i]))
end
for i, n in ipairs(list) do
  V.check(string.format("drag error |K_sim - K| / K at d/l0 = %g", n), math.abs(errs[i]), bound)
  V.check(string.format("unsteadiness of U at d/l0 = %g", n), drifts[i], 0.01)
  if n >= 1 then
    V.check(string.format("near-field slope error |A / A_exact - 1| at d/l0 = %g", n), math.abs(slopes[i] - 1), 0.10)
    V.check(string.format("pressure dipole error |B / B_exact - 1| at d/l0 = %g", n), math.abs(dipoles[i] - 1), 0.15)
  end
end
V.finish("cylinder_drag")
