-- No pressure through walls (docs/method.md, step 8): concrete at rest behind the closed gate of
-- a coarse 2D L-box. The gate is a solid wall 3 particles thick and the horizontal room behind
-- it is dry; before the fix the PPE coupled the concrete to p = 0 behind the gate and under it
-- (12 % of the hydrostatic mean pressure after the first step, the concrete's shear strain
-- 2.1e-2 after 0.2 s at dt = 2 ms; scripts/studies/lbox_rest.lua).
local scc = require "scc"
local lbox = require "scc.lbox"
local E = scc.expect

scc.test("concrete behind the closed gate holds its hydrostatic pressure and stays at rest", function()
  local m, wall_slip, restraint = lbox.paper_concrete(1)
  local l0 = 0.02
  local scene = lbox.build(m, { dim = 2, spacing = l0, gate_start = 1e9, wall_slip = wall_slip, restraint = restraint,
    scene = { dt_max = 2e-3, threads = 1 } })
  scene:run{ t_end = 2e-3, progress = false }
  local x, pr = scene:field("position", "fluid"), scene:field("pressure", "fluid")
  local top = -math.huge
  for i = 1, #x do top = math.max(top, x[i][2]) end
  local sp, sh = 0, 0
  for i = 1, #x do
    sp = sp + pr[i]
    sh = sh + m.density * 9.81 * (top + l0 / 2 - x[i][2])
  end
  print(("after the first step: mean pressure %.0f Pa, hydrostatic %.0f Pa"):format(sp / #x, sh / #x))
  E.that(sp / sh > 0.6, ("mean pressure %.0f %% of hydrostatic"):format(100 * sp / sh))
  -- The column by the gate is not pulled towards it.
  local vx = 0
  for _, v in ipairs(scene:field("velocity", "fluid")) do vx = vx + v[1] end
  E.that(math.abs(vx / #x) < 2e-4, "mean horizontal velocity " .. vx / #x .. " m/s")
  scene:run{ t_end = 0.2, progress = false }
  local strain = 0
  for _, s in ipairs(scene:field("shear_strain", "fluid")) do strain = strain + s end
  print(("mean shear strain at 0.2 s: %.2e"):format(strain / #x))
  E.that(strain / #x < 1e-3, "the resting concrete's structure broke down: mean strain " .. strain / #x)
end)
