-- Shape library of numerical coarse-aggregate (CA) particles for SI/DPMP (reference paper,
-- section 2.2, Fig. 2): the paper's six representative shapes of crushed stone, LO, TR, LA, CO, PR
-- and IR, as sets of elementary-particle (EP) offsets on the l0 lattice for each size. The paper
-- names the shapes and shows them in Fig. 2 but gives neither their names in full nor their EP
-- sets; the forms below are this project's reading, documented with their metrics in
-- docs/aggregates.md (table made by scripts/tools/aggregate_shapes.lua).
--
-- A size is a nominal size in m, the breadth the shape is built for: n = max(1, round(size / l0))
-- lattice cells. What counts for the fit is what the metrics measure afterwards (the short axis
-- of the built cluster, scc.geometry.aggregate_metrics), not the nominal size.
--
--   local shapes = require "scc.aggregates.shapes"
--   local cells = shapes:offsets("TR", 0.02, 0.01)   --> { {0,0,0}, {1,0,0}, {0,1,0} }
--   shapes:define_shape{ name = "ROD", description = "1 x 1 x 3n rod",
--                        offsets = function(size, l0) ... return { {i, j, k}, ... } end }
--   local mine = shapes.new()                        -- an independent copy of the six
--
-- Offsets are integer lattice steps {i, j, k}; a shape may return nil for a size at which it
-- does not exist (a triangle needs two cells a side). Every cluster is checked: integers, no
-- offset twice, one face-connected piece; it is then shifted to start at (0, 0, 0).
local rng = require "scc.rng"

local M = {}
local Library = {}
Library.__index = Library

local function cells_of(size, l0)
  return math.max(1, math.floor(size / l0 + 0.5))
end

local function box(a, b, c, keep)
  local out = {}
  for i = 0, a - 1 do
    for j = 0, b - 1 do
      for k = 0, c - 1 do
        if not keep or keep(i, j, k) then out[#out + 1] = { i, j, k } end
      end
    end
  end
  return out
end

-- The six shapes. n = cells across the breadth.
local builtin = {
  { name = "LO", description = "long (elongated): a 2n x n x n bar (n = 1: two EPs in a row)",
    offsets = function(size, l0)
      local n = cells_of(size, l0)
      return box(2 * n, n, n)
    end },
  { name = "TR", description = "triangular: a right-triangle plate, legs n, i + j < n, n/2 thick (n >= 2)",
    offsets = function(size, l0)
      local n = cells_of(size, l0)
      if n < 2 then return nil end
      return box(n, n, math.max(1, n // 2), function(i, j) return i + j < n end)
    end },
  { name = "LA", description = "lamellar (flat, flaky): an n x n plate, n/3 thick (n >= 2)",
    offsets = function(size, l0)
      local n = cells_of(size, l0)
      if n < 2 then return nil end
      return box(n, n, math.max(1, n // 3))
    end },
  { name = "CO", description = "cubic (blocky): an n x n x n block, corners cut for n >= 3 (n = 1: one EP)",
    offsets = function(size, l0)
      local n = cells_of(size, l0)
      if n < 3 then return box(n, n, n) end
      local e = n - 1
      return box(n, n, n, function(i, j, k)
        return not ((i == 0 or i == e) and (j == 0 or j == e) and (k == 0 or k == e))
      end)
    end },
  { name = "PR", description = "prismatic: a triangular prism, triangle legs n (i + j < n), 2n long (n >= 2)",
    offsets = function(size, l0)
      local n = cells_of(size, l0)
      if n < 2 then return nil end
      return box(n, n, 2 * n, function(i, j) return i + j < n end)
    end },
  { name = "IR", description = "irregular (angular, branched): 0.4 n^3 EPs grown inside an n-cube, each new EP "
                               .. "where it touches the fewest others (seed 1000 + n; n >= 2)",
    offsets = function(size, l0)
      local n = cells_of(size, l0)
      if n < 2 then return nil end
      local r = rng.new(1000 + n)
      local want = math.max(3, math.ceil(0.4 * n * n * n))
      local key = function(i, j, k) return (i * 64 + j) * 64 + k end
      local taken, out = { [key(0, 0, 0)] = true }, { { 0, 0, 0 } }
      local dirs = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } }
      while #out < want do
        local best, cand = math.huge, {}
        for _, c in ipairs(out) do
          for _, d in ipairs(dirs) do
            local i, j, k = c[1] + d[1], c[2] + d[2], c[3] + d[3]
            if i >= 0 and j >= 0 and k >= 0 and i < n and j < n and k < n and not taken[key(i, j, k)] then
              local touch = 0
              for _, e in ipairs(dirs) do
                if taken[key(i + e[1], j + e[2], k + e[3])] then touch = touch + 1 end
              end
              if touch < best then best, cand = touch, { { i, j, k } }
              elseif touch == best then
                local dup = false
                for _, q in ipairs(cand) do
                  if q[1] == i and q[2] == j and q[3] == k then dup = true break end
                end
                if not dup then cand[#cand + 1] = { i, j, k } end
              end
            end
          end
        end
        local pick = cand[r:int(#cand)]
        taken[key(pick[1], pick[2], pick[3])] = true
        out[#out + 1] = pick
      end
      return out
    end },
}

-- Checks a cluster returned by a shape and returns it shifted to start at (0, 0, 0).
local function checked(cells, where)
  if type(cells) ~= "table" then
    error(where .. ": expected an array of {i, j, k} offsets, got " .. type(cells), 0)
  end
  if #cells == 0 then error(where .. ": expected at least one {i, j, k} offset, got an empty table", 0) end
  local lo = { math.huge, math.huge, math.huge }
  local out = {}
  for e, c in ipairs(cells) do
    if type(c) ~= "table" or (#c ~= 2 and #c ~= 3) then
      error(("%s: offset [%d]: expected {i, j, k} of integers, got %s"):format(where, e,
            type(c) == "table" and (#c .. " numbers") or type(c)), 0)
    end
    local v = { c[1], c[2], c[3] or 0 }
    for a = 1, 3 do
      if math.type(v[a]) ~= "integer" then
        if type(v[a]) == "number" and v[a] == math.floor(v[a]) then v[a] = math.tointeger(v[a])
        else
          error(("%s: offset [%d]: expected integer lattice steps (units of l0), got %s"):format(
                where, e, tostring(v[a])), 0)
        end
      end
      lo[a] = math.min(lo[a], v[a])
    end
    out[e] = v
  end
  local seen, key = {}, function(i, j, k) return i .. "," .. j .. "," .. k end
  for e, v in ipairs(out) do
    v[1], v[2], v[3] = v[1] - lo[1], v[2] - lo[2], v[3] - lo[3]
    local kk = key(v[1], v[2], v[3])
    if seen[kk] then
      error(("%s: offset [%d] {%d, %d, %d} (shifted to start at 0) given twice"):format(where, e, v[1], v[2], v[3]), 0)
    end
    seen[kk] = e
  end
  -- one face-connected piece
  local reached, stack, count = { [key(out[1][1], out[1][2], out[1][3])] = true }, { out[1] }, 1
  while #stack > 0 do
    local c = table.remove(stack)
    for _, d in ipairs({ { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } }) do
      local kk = key(c[1] + d[1], c[2] + d[2], c[3] + d[3])
      if seen[kk] and not reached[kk] then
        reached[kk] = true
        count = count + 1
        stack[#stack + 1] = out[seen[kk]]
      end
    end
  end
  if count ~= #out then
    error(("%s: the EPs are not one face-connected piece (%d of %d reached from the first)"):format(
          where, count, #out), 0)
  end
  return out
end
M.checked = checked

-- Defines (or replaces) a shape. def = {name = "XY", description = "...", offsets = f | table}:
-- f(size, l0) returns the offsets for a nominal size (m) or nil; a table maps the breadth in
-- cells n (1, 2, ...) to fixed offsets.
function Library:define_shape(def)
  local where = "shapes:define_shape"
  if type(def) ~= "table" then error(where .. ": expected a definition table, got " .. type(def), 2) end
  for k in pairs(def) do
    if k ~= "name" and k ~= "description" and k ~= "offsets" then
      error(where .. ": unknown key '" .. tostring(k) .. "' (allowed: name, description, offsets)", 2)
    end
  end
  if type(def.name) ~= "string" or not def.name:match("^[%w_]+$") then
    error(where .. ": name: expected a name of letters, digits and _, got " .. tostring(def.name), 2)
  end
  local f = def.offsets
  if type(f) == "table" then
    local t = f
    for n, cells in pairs(t) do
      if math.type(n) ~= "integer" or n < 1 then
        error(where .. ": " .. def.name .. ": offsets: expected a table keyed by the breadth in cells (1, 2, ...), got key "
              .. tostring(n), 2)
      end
      checked(cells, where .. ": " .. def.name .. ": offsets[" .. n .. "]")
    end
    f = function(size, l0) return t[cells_of(size, l0)] end
  elseif type(f) ~= "function" then
    error(where .. ": " .. def.name .. ": offsets: expected a function(size, l0) or a table by cells, got " .. type(f), 2)
  end
  if not self.shapes[def.name] then self.order[#self.order + 1] = def.name end
  self.shapes[def.name] = { name = def.name, description = def.description or "", offsets = f }
  return self.shapes[def.name]
end

-- The names in definition order.
function Library:names()
  local out = {}
  for k, v in ipairs(self.order) do out[k] = v end
  return out
end

-- The checked offsets of shape `name` at nominal size `size` (m) on lattice `l0` (m), or nil when
-- the shape does not exist at that size.
function Library:offsets(name, size, l0)
  local where = "shapes:offsets"
  local s = self.shapes[name]
  if not s then
    error(where .. ": unknown shape '" .. tostring(name) .. "' (defined: " .. table.concat(self.order, ", ") .. ")", 2)
  end
  if type(size) ~= "number" or not (size > 0) then error(where .. ": size: expected > 0 (m), got " .. tostring(size), 2) end
  if type(l0) ~= "number" or not (l0 > 0) then error(where .. ": l0: expected > 0 (m), got " .. tostring(l0), 2) end
  local ok, cells = pcall(s.offsets, size, l0)
  if not ok then error(where .. ": shape " .. name .. " at size " .. size .. " m: " .. tostring(cells), 2) end
  if cells == nil then return nil end
  local ok2, out = pcall(checked, cells, "shape " .. name .. " at size " .. size .. " m")
  if not ok2 then error(where .. ": " .. out, 2) end
  return out
end

function M.new()
  local lib = setmetatable({ shapes = {}, order = {} }, Library)
  for _, d in ipairs(builtin) do lib:define_shape(d) end
  return lib
end

local default = M.new()
default.new = M.new
default.checked = checked
default.cells_of = cells_of
return default
