initial:
  q: [0.2, abc]
model:
  tipe: simplest_walker
