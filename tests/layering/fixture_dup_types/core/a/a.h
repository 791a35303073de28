#pragma once
namespace prismcad {
struct Profile {
  int a = 0;
};
}  // namespace prismcad
