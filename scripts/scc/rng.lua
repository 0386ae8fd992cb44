-- A small seeded random number generator of its own (xorshift64*, Vigna 2016), so that a packing
-- depends only on its seed and never on, or changes, the global math.random state of a script.
-- Lua 5.4 integers are 64-bit with wrap-around, and >> is a logical shift: the sequence is the
-- same on every machine.
local M = {}
local Rng = {}
Rng.__index = Rng

-- seed: an integer (any value; 0 is mapped to a fixed non-zero state).
function M.new(seed)
  if math.type(seed) ~= "integer" then
    error("rng.new: seed: expected an integer, got " .. tostring(seed), 2)
  end
  -- splitmix64 of the seed: nearby seeds give unrelated streams
  local z = seed + 0x9E3779B97F4A7C15
  z = (z ~ (z >> 30)) * 0xBF58476D1CE4E5B9
  z = (z ~ (z >> 27)) * 0x94D049BB133111EB
  z = z ~ (z >> 31)
  if z == 0 then z = 0x2545F4914F6CDD1D end
  return setmetatable({ s = z }, Rng)
end

local function next64(r)
  local x = r.s
  x = x ~ (x >> 12)
  x = x ~ (x << 25)
  x = x ~ (x >> 27)
  r.s = x
  return x * 0x2545F4914F6CDD1D
end

-- uniform in [0, 1)
function Rng:uniform()
  return (next64(self) >> 11) * (1.0 / 9007199254740992.0)
end

-- uniform integer in [1, n]
function Rng:int(n)
  return math.floor(self:uniform() * n) + 1
end

-- Fisher-Yates shuffle of array t in place
function Rng:shuffle(t)
  for i = #t, 2, -1 do
    local j = self:int(i)
    t[i], t[j] = t[j], t[i]
  end
  return t
end

return M
