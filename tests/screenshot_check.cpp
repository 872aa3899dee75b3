// Checks a screenshot of the desktop view (binary PPM from xwdtopnm): that something is drawn
// (many distinct colours, not a blank window) and that the highlight colours are there: the red
// of bodies after a joint at its limit and the green of the wrench arrow; optionally the magenta
// of bodies in contact and the wood brown of test::tableScene's table (view_contact_test.sh).
// Usage: screenshot_check shot.ppm min_colours min_red_pixels min_green_pixels
//                         [min_magenta_pixels min_brown_pixels]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 5 && argc != 7) {
    std::cerr << "usage: screenshot_check shot.ppm min_colours min_red min_green [min_magenta "
                 "min_brown]\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic >> w >> h >> maxval;
  in.get();
  if (!in || magic != "P6" || w <= 0 || h <= 0 || maxval != 255) {
    std::cerr << argv[1] << ": not an 8-bit binary PPM\n";
    return 2;
  }
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * h * 3);
  in.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
  if (!in) {
    std::cerr << argv[1] << ": truncated\n";
    return 2;
  }
  std::set<int> colours;
  long red = 0, green = 0, magenta = 0, brown = 0;
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
    colours.insert((r << 16) | (g << 8) | b);
    if (r > 150 && g < 60 && b < 60) ++red;       // limit highlight (0.9, 0.1, 0.1)
    if (g > 120 && r < 80 && b < 80) ++green;     // wrench arrow (0.1, 0.75, 0.1)
    if (r > 150 && b > 150 && g < 90) ++magenta;  // contact (kContactColour 0.85, 0.1, 0.85)
    // table (0.55, 0.38, 0.22), shaded: r > g > b, each step at least 20, not red or grey
    if (r > 60 && r - g > 20 && g - b > 20 && g > 40) ++brown;
  }
  std::cout << w << "x" << h << ": " << colours.size() << " colours, " << red << " red, " << green
            << " green, " << magenta << " magenta, " << brown << " brown pixels\n";
  bool ok = static_cast<long>(colours.size()) >= std::atol(argv[2]) && red >= std::atol(argv[3]) &&
            green >= std::atol(argv[4]);
  if (argc == 7) ok = ok && magenta >= std::atol(argv[5]) && brown >= std::atol(argv[6]);
  if (!ok) std::cerr << "screenshot check failed\n";
  return ok ? 0 : 1;
}
