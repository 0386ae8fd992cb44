-- Two-phase concrete (DPMP, SI/DPMP; reference paper sections 2.1-2.2): fill a region with CA
-- particles (rigid clusters of EPs, scene:add_body) placed at random on the fill lattice without
-- overlap until the CA volume fraction is reached, and mortar particles in the rest.
--
--   local info = concrete.place(scene, region, {
--     dim = 3, spacing = l0,                       -- the scene's (the bindings do not tell them)
--     formwork = box.formwork, exclude = {...}, bars = bars,   -- as for scene:lattice_points
--     mortar = "mortar", aggregate = "ca",          -- material names or handles
--     fraction = 0.342,                             -- CA volume fraction (EPs / lattice points)
--     gradation = fit,                              -- gradation.fit{...}: the mixture of CA
--     seed = 1 })                                   -- another seed, another packing
--
-- The mixture: each CA is drawn (seeded) from the fit's candidates with probability in proportion
-- to their fitted counts, until the drawn EPs reach the target; SI/DPMP CA take the candidate's
-- cluster, DPMP CA a new random cluster in its spherical envelope (aggregates.dpmp). The drawn CA
-- are placed largest first, each turned by one of the 24 lattice rotations (4 in 2D) and tried at
-- up to `tries` random lattice points; a CA that finds no free place is dropped, and more are
-- drawn until the target is met. Every EP takes a lattice point no other EP or mortar particle
-- has. Errors when the fraction cannot be reached.
local rng = require "scc.rng"

local M = {}

-- The 24 proper rotations of the cube lattice: signed axis permutations of determinant +1.
local ROT3 = {}
do
  local perms = { { 1, 2, 3, 1 }, { 2, 3, 1, 1 }, { 3, 1, 2, 1 }, { 1, 3, 2, -1 }, { 3, 2, 1, -1 }, { 2, 1, 3, -1 } }
  for _, p in ipairs(perms) do
    for sx = -1, 1, 2 do
      for sy = -1, 1, 2 do
        for sz = -1, 1, 2 do
          if sx * sy * sz * p[4] == 1 then ROT3[#ROT3 + 1] = { p[1], p[2], p[3], sx, sy, sz } end
        end
      end
    end
  end
  assert(#ROT3 == 24)
end
local ROT2 = { { 1, 2, 3, 1, 1, 1 }, { 2, 1, 3, -1, 1, 1 }, { 1, 2, 3, -1, -1, 1 }, { 2, 1, 3, 1, -1, 1 } }

local function rotate(cells, R)
  local out = {}
  for e, c in ipairs(cells) do out[e] = { R[4] * c[R[1]], R[5] * c[R[2]], R[6] * c[R[3]] } end
  return out
end

local function fail(msg) error("concrete.place: " .. msg, 3) end

function M.place(scene, region, def)
  if type(def) ~= "table" then fail("expected a definition table as argument 3, got " .. type(def)) end
  local allowed = { dim = 1, spacing = 1, formwork = 1, exclude = 1, bars = 1, mortar = 1, aggregate = 1, fraction = 1,
                    gradation = 1, library = 1, seed = 1, tries = 1, velocity = 1 }
  for k in pairs(def) do
    if not allowed[k] then fail("unknown key '" .. tostring(k) .. "'") end
  end
  local dim, l0 = def.dim, def.spacing
  if dim ~= 2 and dim ~= 3 then fail("dim: expected 2 or 3 (the scene's), got " .. tostring(dim)) end
  if type(l0) ~= "number" or not (l0 > 0) then fail("spacing: expected > 0 (m, the scene's), got " .. tostring(l0)) end
  local fraction = def.fraction
  if type(fraction) ~= "number" or not (fraction > 0 and fraction < 1) then
    fail("fraction: expected in (0, 1), got " .. tostring(fraction))
  end
  local g = def.gradation
  if type(g) ~= "table" or type(g.candidates) ~= "table" then
    fail("gradation: expected a fit (gradation.fit{...}), got " .. type(g))
  end
  if math.abs(g.l0 - l0) > 1e-12 * l0 then
    fail(("gradation: fitted for l0 = %g m, the scene's spacing is %g m"):format(g.l0, l0))
  end
  local seed = def.seed or 1
  if math.type(seed) ~= "integer" then fail("seed: expected an integer, got " .. tostring(seed)) end
  local tries = def.tries or 500
  if math.type(tries) ~= "integer" or tries < 1 then fail("tries: expected an integer >= 1, got " .. tostring(tries)) end
  if def.mortar == nil then fail("mortar: expected a material (name or handle), got nil") end
  if def.aggregate == nil then fail("aggregate: expected a material (name or handle), got nil") end
  local dpmp = g.method == "dpmp" and require "scc.aggregates.dpmp" or nil

  local mix, total = {}, 0
  for _, c in ipairs(g.candidates) do
    if (c.count or 0) > 0 then
      if not dpmp and dim == 2 then
        for _, e in ipairs(c.cells) do
          if e[3] ~= 0 then fail(("a 2D scene takes planar clusters: shape %s at %g m has EPs off the plane"):format(c.shape, c.size)) end
        end
      end
      total = total + c.count
      mix[#mix + 1] = { cand = c, cum = total }
    end
  end
  if total == 0 then fail("gradation: no CA with a count > 0") end

  local lp = { formwork = def.formwork, exclude = def.exclude, bars = def.bars }
  local pts, volume = scene:lattice_points(region, lp)
  local N = #pts // dim
  if N * dim ~= #pts then fail(("lattice_points gave %d numbers, not a multiple of dim = %d"):format(#pts, dim)) end
  local lo = { math.huge, math.huge, math.huge }
  for q = 0, N - 1 do
    for a = 1, dim do lo[a] = math.min(lo[a], pts[q * dim + a]) end
  end
  local P = 1 << 20
  local function key(i, j, k) return (i * P + j) * P + k end
  local free, ijk = {}, {}
  for q = 0, N - 1 do
    local i = math.floor((pts[q * dim + 1] - lo[1]) / l0 + 0.5)
    local j = math.floor((pts[q * dim + 2] - lo[2]) / l0 + 0.5)
    local k = dim == 3 and math.floor((pts[q * dim + 3] - lo[3]) / l0 + 0.5) or 0
    free[key(i, j, k)] = q + 1
    ijk[q + 1] = { i, j, k }
  end
  local target = math.floor(fraction * N + 0.5)
  if target < 1 then fail(("fraction %g of %d lattice points is no EP"):format(fraction, N)) end

  local r = rng.new(seed)
  local function draw()
    local u = r:uniform() * total
    for _, m in ipairs(mix) do
      if u < m.cum then return m.cand end
    end
    return mix[#mix].cand
  end
  local function make(c)
    local cells = dpmp and dpmp.offsets(c.size, l0, r, dim) or c.cells
    return { cand = c, cells = cells, eps = #cells }
  end
  -- draw to the target (the last CA kept if that lands closer to it)
  local list, drawn = {}, 0
  while drawn < target do
    local ca = make(draw())
    if drawn + ca.eps - target > target - drawn then break end
    list[#list + 1] = ca
    drawn = drawn + ca.eps
  end
  for e, ca in ipairs(list) do ca.order = e end
  table.sort(list, function(a, b) if a.eps ~= b.eps then return a.eps > b.eps end return a.order < b.order end)

  local used, placed, placed_eps, skipped = {}, {}, 0, 0
  local rots = dim == 3 and ROT3 or ROT2
  local function try_place(ca)
    local cells = rotate(ca.cells, rots[r:int(#rots)])
    for _ = 1, tries do
      local a = ijk[r:int(N)]
      local qs, ok = {}, true
      for e, c in ipairs(cells) do
        local q = free[key(a[1] + c[1], a[2] + c[2], a[3] + c[3])]
        if not q or used[q] then ok = false break end
        qs[e] = q
      end
      if ok then
        for _, q in ipairs(qs) do used[q] = true end
        placed[#placed + 1] = { ca = ca, points = qs }
        placed_eps = placed_eps + #qs
        return true
      end
    end
    return false
  end
  for _, ca in ipairs(list) do
    if not try_place(ca) then skipped = skipped + 1 end
  end
  -- top up: more CA drawn until the target is met (each no larger than what is missing, if any is)
  local extra = 0
  local max_extra = 10 * #list + 100
  while target - placed_eps > 0 and extra < max_extra do
    local missing = target - placed_eps
    local ca = make(draw())
    extra = extra + 1
    if ca.eps - missing <= missing then
      if not try_place(ca) then skipped = skipped + 1 end
    end
  end
  local tol = 0
  for _, m in ipairs(mix) do tol = math.max(tol, m.cand.eps) end
  if target - placed_eps > tol then
    fail(("CA fraction %.4g not reached: %d of %d EPs placed (%.4g of %d lattice points) with %d CA; %d CA found no free place in %d tries each"):format(
         fraction, placed_eps, target, placed_eps / N, N, #placed, skipped, tries))
  end

  -- add the bodies, then the mortar
  local bodies = {}
  local vel = def.velocity and { velocity = def.velocity } or nil
  for e, pl in ipairs(placed) do
    local pos = {}
    for m, q in ipairs(pl.points) do
      local base = (q - 1) * dim
      pos[m] = dim == 3 and { pts[base + 1], pts[base + 2], pts[base + 3] } or { pts[base + 1], pts[base + 2] }
    end
    local id = vel and scene:add_body(def.aggregate, pos, vel) or scene:add_body(def.aggregate, pos)
    bodies[e] = { body = id, shape = pl.ca.cand.shape, size = pl.ca.cand.size, eps = #pl.points }
  end
  local rest = {}
  for q = 1, N do
    if not used[q] then
      local base = (q - 1) * dim
      for a = 1, dim do rest[#rest + 1] = pts[base + a] end
    end
  end
  local mortar = 0
  if #rest > 0 then
    mortar = vel and scene:add_particles(def.mortar, rest, vel) or scene:add_particles(def.mortar, rest)
  end
  -- what the placed CA amount to (CA dropped or drawn by chance shift them from the fit): the
  -- candidates with the placed counts (DPMP: nominal sizes, SI not measured)
  local gradation = require "scc.gradation"
  local cands, counts, index = {}, {}, {}
  for _, pl in ipairs(placed) do
    local c = pl.ca.cand
    if not index[c] then cands[#cands + 1] = c; counts[#cands] = 0; index[c] = #cands end
    counts[index[c]] = counts[index[c]] + 1
  end
  -- every fill says what it holds against what was asked (as scene:fill does)
  local unit, uname = dim == 3 and 1e3 or 1e4, dim == 3 and "L" or "cm^2"
  io.write(("concrete.place: %d particles of %.4g mm (%d CA EPs, %d mortar): " .. (dim == 3 and "%.3f" or "%.1f") ..
            " %s filled, " .. (dim == 3 and "%.3f" or "%.1f") .. " %s requested (%+.1f %%)\n")
           :format(placed_eps + mortar, def.spacing * 1e3, placed_eps, mortar, volume.filled * unit, uname,
                   volume.requested * unit, uname,
                   volume.requested > 0 and 100 * (volume.filled / volume.requested - 1) or 0))
  return { points = N, target = target, ca_eps = placed_eps, mortar = mortar, fraction = placed_eps / N,
           volume = volume, bodies = bodies, skipped = skipped, seed = seed, method = g.method,
           measures = #cands > 0 and gradation.measure(cands, counts) or nil }
end

-- Writes body number, shape, nominal size (mm) and EP count of every CA as CSV: the frames carry
-- the body number of each particle (field "body"), this table what each body is.
function M.write_bodies(info, path)
  local f, err = io.open(path, "w")
  if not f then error("concrete.write_bodies: cannot write " .. tostring(path) .. ": " .. tostring(err), 2) end
  f:write("body,shape,size_mm,eps\n")
  for _, b in ipairs(info.bodies) do f:write(string.format("%d,%s,%.6g,%d\n", b.body, b.shape, b.size * 1000, b.eps)) end
  f:close()
end

-- CA counts per shape and per size class of a placement (the bodies list).
function M.summary(info)
  local by_shape, n = {}, 0
  for _, b in ipairs(info.bodies) do
    by_shape[b.shape] = (by_shape[b.shape] or 0) + 1
    n = n + 1
  end
  return { ca = n, by_shape = by_shape }
end

return M
