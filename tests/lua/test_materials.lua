-- Material laws from Lua: every model, the paper's parameter sets (Tables 3 and 4).
local scc = require "scc"

local t4 = scc.materials.table4("concrete_1")
assert(t4.model == "vgm" and t4.contact_angle == 0.61 and t4.basic_viscosity == 700 and t4.strain_decay == 2.54)
assert(t4.water_cohesion == 124.6 and t4.yield_shear_rate == 0.11 and t4.friction_angle == 0.15)
local c2 = scc.materials.table4("concrete_2", { name = "c2", density = 2350 })
assert(c2.name == "c2" and c2.density == 2350 and c2.basic_viscosity == 430)
local ca = scc.materials.table3("lca")
assert(ca.model == "ca_assembly" and ca.mode == "friction" and ca.plastic_viscosity == 1336 and ca.friction_coefficient == 0.8)
local mo = scc.materials.mortar()
assert(mo.model == "mortar" and mo.friction_angle == 0.12 and mo.plastic_viscosity == 172)
local re = scc.materials.restraint("concrete_1")
assert(re.a == 1090 and re.b == 1180 and re.gamma_f == 0.76)
local ok, err = pcall(scc.materials.table4, "concrete_9")
assert(not ok and err:find("scc.materials.table4: ", 1, true), err)

local scene = scc.scene{ dim = 3, spacing = 0.01 }
t4.name, t4.density = "concrete", 2300
local m = scene:material(t4)
assert(m.model == "vgm" and m.density == 2300)
mo.name, mo.density = "mortar", 2150
assert(scene:material(mo).model == "mortar")
ca.name, ca.density = "ca", 2700
assert(scene:material(ca).model == "ca_assembly")
assert(scene:material{ name = "paste", density = 2300, model = "bingham", viscosity = 50, yield_stress = 50,
                       preyield_viscosity = 5e4 }.model == "bingham")
assert(scene:material{ name = "paste2", model = "bingham", plastic_viscosity = 50 }.id == 4)
assert(scene:material{ name = "ca16", model = "ca_assembly", mode = "scaled_eq16", reference_normal_stress = 500 }.id == 5)
ok, err = pcall(function()
  scene:material{ name = "x", model = "bingham", viscosity = 1, plastic_viscosity = 2 }
end)
assert(not ok and err:find("viscosity and plastic_viscosity: give one of them", 1, true), err)
ok, err = pcall(function() scene:material{ name = "x", model = "bingham", plastic_viscosity = 2, preyield_viscosity = 1 } end)
assert(not ok and err:find("scene:material: preyield_viscosity: expected", 1, true), err)
print("test_materials: ok")
