// calib/io/html.hpp: the markdown subset the reports use, converted with every piece of text
// escaped; expected HTML written out by hand.
#include "calib/io/html.hpp"

#include <catch2/catch.hpp>

using calib::io::html_escape;
using calib::io::html_report;
using calib::io::markdown_to_html;

TEST_CASE("html_escape: the five metacharacters, nothing else", "[io][html]") {
  CHECK(html_escape("a<b>&\"c\"'d'") == "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
  CHECK(html_escape("A1 = 0.5 MPa, 95 % [0.4, 0.6]") == "A1 = 0.5 MPa, 95 % [0.4, 0.6]");
  CHECK(html_escape("&amp;") == "&amp;amp;");  // already-escaped text is text too
}

TEST_CASE("markdown_to_html: headings, paragraphs, line breaks, lists, bold, code", "[io][html]") {
  CHECK(markdown_to_html("# Report: <x>\n") == "<h1>Report: &lt;x&gt;</h1>\n");
  CHECK(markdown_to_html("## Stage a&b\n") == "<h2>Stage a&amp;b</h2>\n");
  CHECK(markdown_to_html("one\ntwo\n\nthree\n") == "<p>one\ntwo</p>\n<p>three</p>\n");
  CHECK(markdown_to_html("first  \nsecond\n") == "<p>first<br>\nsecond</p>\n");
  CHECK(markdown_to_html("- a < b\n- **c**\n") ==
        "<ul>\n<li>a &lt; b</li>\n<li><strong>c</strong></li>\n</ul>\n");
  CHECK(markdown_to_html("x **stable** and `tyre.k`.\n") ==
        "<p>x <strong>stable</strong> and <code>tyre.k</code>.</p>\n");
  CHECK(markdown_to_html("a ** b\n") == "<p>a ** b</p>\n");  // unmatched: literal
  // A paragraph ends where a list or heading starts, even without a blank line.
  CHECK(markdown_to_html("Identifiability:\n- A1 weak\n") ==
        "<p>Identifiability:</p>\n<ul>\n<li>A1 weak</li>\n</ul>\n");
}

TEST_CASE("markdown_to_html: pipe tables with and without a header row", "[io][html]") {
  CHECK(markdown_to_html("| p | value |\n|---|---|\n| A1 | 0.5 |\n| <e> | [1, 2] |\n") ==
        "<table>\n<tr><th>p</th><th>value</th></tr>\n<tr><td>A1</td><td>0.5</td></"
        "tr>\n<tr><td>&lt;e&gt;</td><td>[1, 2]</td></tr>\n</table>\n");
  CHECK(markdown_to_html("| a | b |\n") == "<table>\n<tr><td>a</td><td>b</td></tr>\n</table>\n");
  // Empty cells stay cells (the plate-impact tables have them).
  CHECK(markdown_to_html("| x | | y |\n") ==
        "<table>\n<tr><td>x</td><td></td><td>y</td></tr>\n</table>\n");
}

TEST_CASE("html_report: a complete document, title escaped, figures after the text", "[io][html]") {
  const std::string h = html_report(
      "fit <a&b>", "# T\n", {{"cap <1>", "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>\n"}});
  CHECK(h.rfind("<!DOCTYPE html>\n<html lang=\"en\">", 0) == 0);
  CHECK(h.find("<title>fit &lt;a&amp;b&gt;</title>") != std::string::npos);
  CHECK(h.find("<meta charset=\"utf-8\">") != std::string::npos);
  CHECK(h.find("default-src 'none'") != std::string::npos);
  const auto t = h.find("<h1>T</h1>"), f = h.find("<figure>\n<svg");
  REQUIRE(t != std::string::npos);
  REQUIRE(f != std::string::npos);
  CHECK(t < f);
  CHECK(h.find("<figcaption>cap &lt;1&gt;</figcaption>") != std::string::npos);
  CHECK(h.find("</body>\n</html>\n") != std::string::npos);
  CHECK(html_report("t", "x", {}).find("<figure>") == std::string::npos);
}
