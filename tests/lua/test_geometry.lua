local scc = require "scc"
local g = scc.geometry
local E = scc.expect
local function err(f, ...)
  local ok, msg = pcall(f, ...)
  E.that(not ok, "expected an error")
  return msg
end
local function expect_err(pattern, f, ...)
  local msg = err(f, ...)
  if not msg:find(pattern, 1, true) then error("message '" .. msg .. "' lacks '" .. pattern .. "'", 2) end
  print("ok error: " .. msg)
end

local b = g.box{min = {0, 0, 0}, max = {0.1, 0.1, 0.1}}  -- (the errors of Solid:write use it too)

scc.test("solids, formwork, lbox, rebar rows, bars and a mesh round trip", function()
  E.that(b:contains(0.05, 0.05, 0.05))
  E.that(not b:contains(0.2, 0.05, 0.05))
  E.that(b:contains{0.05, 0.05, 0.05})
  E.that(math.abs(b:distance(0.2, 0.05, 0.05) - 0.1) < 1e-12)
  E.that(math.abs(b:volume() - 1e-3) < 1e-15)
  local bb = b:bounds()
  E.that(bb.max[3] == 0.1 and bb.min[1] == 0)
  print(tostring(b))
  local x, y, z = b:closest_point(0.05, 0.05, 0.3)
  E.that(x == 0.05 and z == 0.1)
  local b2 = g.box{min = {0, 0}, max = {0.1, 0.1}}
  E.that(b2:contains(0.05, 0.05))
  E.that(math.abs(b2:volume() - 0.01) < 1e-15, b2:volume())
  local ob = g.open_box{min = {0, 0, 0}, max = {1, 1, 1}}
  print(tostring(ob), #ob:openings())
  E.that(#ob:cavity() == 1 and #ob:openings() == 1)
  local c = g.cylinder{a = {0, 0, 0}, b = {0, 0, 1}, radius = 0.1}
  E.that(math.abs(c:volume() - math.pi * 0.01) < 1e-12)
  local disc = g.cylinder{center = {0.5, 0.5}, radius = 0.1}
  E.that(disc:contains(0.55, 0.5))
  local f = g.frustum{a = {0, 0, 0}, b = {0, 0, 0.3}, radius_a = 0.1, radius_b = 0.05}
  print(tostring(f))
  local fw = g.formwork{cavity = {b}, obstacles = c}
  print(tostring(fw))
  local lb = g.lbox{spacing = 0.01}
  print(tostring(lb.formwork), tostring(lb.gate), lb.gate_slot.min[1], lb.gate_slot.max[3], lb.h_room, lb.horizontal_top)
  E.that(math.abs(lb.vertical_room:volume() - 0.024) < 1e-12)
  local lb2 = g.lbox{dim = 2}
  E.equal(lb2.dim, 2)
  local lbd = g.lbox()
  E.equal(lbd.spacing, 0.01)
  local rows = g.rebar_rows{}
  E.equal(#rows, 9, #rows)
  print(tostring(rows), rows:get(2).a[2], rows:get(2).radius)
  local r2 = g.rebar_rows{axis = "z", along = "y", rows = {0.5}, count = 2}
  E.equal(#r2, 2)
  local bar = g.bar{a = {0, 0, 0}, b = {0, 0, 1}, radius = 0.005}
  E.equal(#bar, 1)
  -- write + mesh round trip
  local path = os.tmpname() .. ".off"
  b:write(path)
  local m = g.mesh{file = path}
  E.that(m:contains(0.05, 0.05, 0.05) and not m:contains(0.15, 0.05, 0.05))
  local mt = g.mesh{file = path, translate = {1, 0, 0}}
  E.that(mt:contains(1.05, 0.05, 0.05))
  print(tostring(m))
  os.remove(path)
end)

scc.test("errors name the function, the key and what was expected", function()
  -- errors
  expect_err("scc.geometry.box: min: expected a table of 2 or 3 numbers, got string", g.box, {min = "a", max = {1, 1, 1}})
  expect_err("scc.geometry.box: max: expected 3 numbers like min, got 2", g.box, {min = {0, 0, 0}, max = {1, 1}})
  expect_err("scc.geometry.box: max: expected max > min", g.box, {min = {0, 0, 0}, max = {1, 0, 1}})
  expect_err("scc.geometry.box: unknown key 'mx'", g.box, {min = {0, 0, 0}, mx = {1, 1, 1}})
  expect_err("scc.geometry.box: expected a definition table, got no value", g.box)
  expect_err("scc.geometry.cylinder: radius: expected > 0, got -1", g.cylinder, {a = {0, 0, 0}, b = {0, 0, 1}, radius = -1})
  expect_err("scc.geometry.cylinder: radius: expected a number, got nil", g.cylinder, {a = {0, 0, 0}, b = {0, 0, 1}})
  expect_err("scc.geometry.cylinder: b: expected a point other than a", g.cylinder, {a = {0, 0, 0}, b = {0, 0, 0}, radius = 1})
  expect_err("scc.geometry.frustum: radius_a: expected >= 0, got -0.1", g.frustum, {a = {0, 0, 0}, b = {0, 0, 1}, radius_a = -0.1, radius_b = 1})
  expect_err("scc.geometry.mesh: file: expected a file name (string), got nil", g.mesh, {})
  expect_err("scc.geometry.mesh: mesh: cannot open file: /nonexistent.off", g.mesh, {file = "/nonexistent.off"})
  -- malformed meshes (tests/fuzz/meshes.lua has them all): clear errors, no crash
  do
    local function mesh_file(ext, text)
      local p = os.tmpname() .. ext
      local f = assert(io.open(p, "wb")); f:write(text); f:close()
      return p
    end
    local cube_v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    local p1 = mesh_file(".obj", cube_v .. "f 0 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n")
    expect_err("vertex index out of range (8 vertices)", g.mesh, {file = p1})  -- was a segfault (index 0)
    local tri = string.pack("<fff", 0, 0, 0) .. string.pack("<fffffffff", 0 / 0, 0, 0, 1, 0, 0, 0, 1, 0) .. string.pack("<I2", 0)
    local p2 = mesh_file(".stl", ("x"):rep(80) .. string.pack("<I4", 1) .. tri)
    expect_err("vertex 1: expected finite coordinates within 1e9 m", g.mesh, {file = p2})  -- was SIGFPE (NaN)
    local p3 = mesh_file(".off", "OFF\n4 4 0\n0 0 0\n1e300 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
    expect_err("vertex 2: expected finite coordinates within 1e9 m, got [1e+300,0,0]", g.mesh, {file = p3})
    for _, p in ipairs{p1, p2, p3} do os.remove(p) end
  end
  -- found by tests/fuzz: CGAL printed "Could not create file." besides the error
  expect_err("scc.Solid:write: solid: cannot write the surface mesh to: /proc/x.off", b.write, b, "/proc/x.off")
  expect_err("expected a file name ending in .off, .obj, .stl or .ply) to: x.xyz", b.write, b, "x.xyz")
  expect_err("scc.geometry.lbox: h_room: expected in (0, vertical_height", g.lbox, {h_room = 0.7})
  expect_err("scc.geometry.lbox: dim: expected in [2, 3], got 4", g.lbox, {dim = 4})
  expect_err("scc.geometry.lbox: spacing: expected > 0, got 0", g.lbox, {spacing = 0})
  expect_err("scc.geometry.lbox: horizontal_top: expected a boolean, got string", g.lbox, {horizontal_top = "yes"})
  expect_err("scc.geometry.lbox: unknown key 'hroom'", g.lbox, {hroom = 0.1})
  expect_err("scc.geometry.rebar_rows: axis: expected one of \"x\", \"y\", \"z\", got \"w\"", g.rebar_rows, {axis = "w"})
  expect_err("scc.geometry.rebar_rows: along: expected an axis other than axis", g.rebar_rows, {axis = "y", along = "y"})
  expect_err("scc.geometry.rebar_rows: count: expected an integer, got 1.5", g.rebar_rows, {count = 1.5})
  expect_err("scc.geometry.rebar_rows: rows: expected an array of numbers, got string at [2]", g.rebar_rows, {rows = {0.1, "a"}})
  expect_err("scc.geometry.rebar_rows: to: expected > from", g.rebar_rows, {from = 1, to = 0})
  expect_err("scc.geometry.formwork: cavity: expected a solid or an array of solids, got number at [1]", g.formwork, {cavity = {1}})
  expect_err("scc.geometry.formwork: cavity: expected a solid or an array of at least one solid, got none", g.formwork, {})
  expect_err("scc.Solid expected", b.contains, 1, 2, 3)
end)

scc.test("a typo in a script shows the script position", function()
  -- a typo in a script shows the script position
  local msg = err(g.box, {min = {0}, max = {1}})
  print("with position: " .. msg)
  E.that(msg:find("test_geometry.lua") or msg:find("scc.geometry.box"))
  collectgarbage()
  local ok, msg = pcall(function() return g.box{min = {0}, max = {1}} end)
  print(msg)
  E.that(msg:find("^[^:]*test_geometry[%w_]*.lua:%d+: scc.geometry.box"))
  local ok2, msg2 = pcall(function() return g.mesh{file = "/nonexistent.off"} end)
  print(msg2)
  E.that(msg2:find("^[^:]*test_geometry[%w_]*.lua:%d+: scc.geometry.mesh"))
end)
