#include "app/studio/script.h"

#include <catch2/catch.hpp>

using namespace styleerd;
using namespace styleerd::studio;

TEST_CASE("Scripts: every bad line is an error with file and line", "[script]") {
  auto error_of = [](const std::string& text) {
    Result<std::vector<ScriptCommand>> r = parse_script(text, "t.script");
    return r.ok() ? std::string() : r.error();
  };
  CHECK(error_of("demo\nfly away\n") == "t.script:2: unknown command 'fly'");
  CHECK(error_of("alpha\n").find("t.script:1:") == 0);
  CHECK(error_of("alpha high\n").find("not a number") != std::string::npos);
  CHECK(error_of("alpha 0.5 0.6\n").find("needs 1 number") != std::string::npos);
  CHECK(error_of("open\n").find("needs a path") != std::string::npos);
  CHECK(error_of("online maybe\n").find("'on' or 'off'") != std::string::npos);
  CHECK(error_of("pace slow\n").find("'on' or 'off'") != std::string::npos);
  CHECK(error_of("smooth\n").find("t.script:1:") == 0);
  CHECK(error_of("foot-lock on\npace off\nsmooth on\n").empty());
  CHECK(error_of("input-detail fade\n").empty());
  CHECK(error_of("via-neutral off\nvia-neutral on\n").empty());
  CHECK(error_of("own-stance on\n").empty());
  CHECK(error_of("feet-follow on\nfeet-follow off\n").empty());
  CHECK(error_of("feet-follow maybe\n").find("'on' or 'off'") != std::string::npos);
  CHECK(error_of("via-neutral\n").find("'on' or 'off'") != std::string::npos);
  CHECK(error_of("input-detail\n").find("t.script:1:") == 0);
  CHECK(error_of("play -3\n").find("count >= 0") != std::string::npos);
  CHECK(error_of("quit now\n").find("takes no argument") != std::string::npos);
  CHECK(error_of("export-frames /tmp/out jpg\n").find("'png' or 'exr'") != std::string::npos);
  CHECK(error_of("export-frames /tmp/out png 0\n").find("count >= 1") != std::string::npos);
  CHECK(error_of("show\n").find("needs one name") != std::string::npos);
  CHECK(error_of("curve-key 1\n").find("needs 2 number") != std::string::npos);
  CHECK(error_of("window 100 80\n").find("from 320x240") != std::string::npos);
  CHECK(error_of("undo 2\n").find("takes no argument") != std::string::npos);
  CHECK(error_of("export-range 3\n").find("needs 2 number") != std::string::npos);
  CHECK(error_of("display\n").find("needs one name") != std::string::npos);
  Result<std::vector<ScriptCommand>> missing = load_script("/nonexistent/a.script");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().find("/nonexistent/a.script") != std::string::npos);
}

TEST_CASE("Scripts: commands, arguments, comments and paths with spaces", "[script]") {
  Result<std::vector<ScriptCommand>> r = parse_script(
      "# a comment\n"
      "open /tmp/my clips/walk.bvh   \n"
      "\n"
      "style elderly  # trailing comment\n"
      "curve-key 1.5 0.25\n"
      "export-frames /tmp/out dir exr\n"
      "export-frames /tmp/out png 12\n"
      "quit\n",
      "t.script");
  REQUIRE(r.ok());
  const std::vector<ScriptCommand>& c = *r;
  REQUIRE(c.size() == 6);
  CHECK(c[0].verb == "open");
  CHECK(c[0].args[0] == "/tmp/my clips/walk.bvh");
  CHECK(c[0].line == 2);
  CHECK(c[1].args[0] == "elderly");
  CHECK(c[2].number(0) == 1.5);
  CHECK(c[2].number(1) == 0.25);
  CHECK(c[3].args[0] == "/tmp/out dir");
  CHECK(c[3].args[1] == "exr");
  CHECK(c[3].args.size() == 2);
  CHECK(c[4].args == std::vector<std::string>{"/tmp/out", "png", "12"});
  CHECK(c[5].verb == "quit");
  CHECK(c[5].line == 8);
}

TEST_CASE("Scripts: undo and redo and display and window and export options parse", "[script]") {
  Result<std::vector<ScriptCommand>> script = parse_script(
      "undo\nredo\ndisplay mesh+bones\nwindow 1920 1080\nexport-range 5 -1\n"
      "export-view stylized\n",
      "t.script");
  INFO(script.error());
  REQUIRE(script.ok());
  const std::vector<ScriptCommand>& c = *script;
  REQUIRE(c.size() == 6);
  CHECK(c[0].verb == "undo");
  CHECK(c[1].verb == "redo");
  CHECK(c[2].args[0] == "mesh+bones");
  CHECK(c[3].number(0) == 1920);
  CHECK(c[3].number(1) == 1080);
  CHECK(c[4].number(1) == -1);
  CHECK(c[5].args[0] == "stylized");
}

TEST_CASE("Scripts: the mapping verbs parse, a source joint may contain spaces", "[script]") {
  Result<std::vector<ScriptCommand>> r = parse_script(
      "map-joint Hand_L mixamorig:LeftHand\n"
      "map-joint Spine synthesize\n"
      "map-joint Chest Armature Spine 1  \n"
      "map-save /tmp/a map.json\nmap-load /tmp/a map.json\nmap-reset\nmap-forget\n"
      "show mapping\n",
      "m.script");
  REQUIRE(r.ok());
  REQUIRE(r->size() == 8);
  CHECK((*r)[0].verb == "map-joint");
  CHECK((*r)[0].args == std::vector<std::string>{"Hand_L", "mixamorig:LeftHand"});
  CHECK((*r)[1].args == std::vector<std::string>{"Spine", "synthesize"});
  CHECK((*r)[2].args == std::vector<std::string>{"Chest", "Armature Spine 1"});
  CHECK((*r)[3].args == std::vector<std::string>{"/tmp/a map.json"});
  CHECK((*r)[4].verb == "map-load");
  CHECK((*r)[5].args.empty());
  CHECK((*r)[6].verb == "map-forget");
  CHECK((*r)[7].args == std::vector<std::string>{"mapping"});

  auto error_of = [](const std::string& text) {
    Result<std::vector<ScriptCommand>> bad = parse_script(text, "m.script");
    return bad.ok() ? std::string() : bad.error();
  };
  CHECK_THAT(error_of("map-joint Hand_L\n"),
             Catch::StartsWith("m.script:1:") && Catch::Contains("a model joint and a source"));
  CHECK_THAT(error_of("map-joint\n"), Catch::Contains("a model joint and a source"));
  CHECK_THAT(error_of("map-save\n"), Catch::Contains("needs a path"));
  CHECK_THAT(error_of("map-reset now\n"), Catch::Contains("takes no argument"));
}

TEST_CASE("Scripts: the teach verbs parse and check their counts", "[script]") {
  Result<std::vector<ScriptCommand>> r = parse_script(
      "teach-steps 3\n"
      "teach-neutral-takes 0\n"
      "teach-neutral /data/my takes\n"
      "teach-output /tmp/out dir/m.model\n"
      "teach sneaky\n"
      "teach-wait-step 1\n"
      "teach-stop\n"
      "teach-cancel\n"
      "show teach\n",
      "t.script");
  REQUIRE(r.ok());
  REQUIRE(r->size() == 9);
  CHECK((*r)[0].number(0) == 3);
  CHECK((*r)[2].args == std::vector<std::string>{"/data/my takes"});
  CHECK((*r)[3].args == std::vector<std::string>{"/tmp/out dir/m.model"});
  CHECK((*r)[4].args == std::vector<std::string>{"sneaky"});
  CHECK((*r)[8].args == std::vector<std::string>{"teach"});
  auto error_of = [](const std::string& text) {
    Result<std::vector<ScriptCommand>> bad = parse_script(text, "t.script");
    return bad.ok() ? std::string() : bad.error();
  };
  CHECK(error_of("teach\n") == "t.script:1: 'teach' needs one name");
  CHECK(error_of("teach two words\n") == "t.script:1: 'teach' needs one name");
  CHECK(error_of("teach-steps 0\n") == "t.script:1: 'teach-steps' needs a count from 1 to 1000000");
  CHECK(error_of("teach-steps many\n") == "t.script:1: 'many' is not a number");
  CHECK(error_of("teach-neutral-takes -1\n") ==
        "t.script:1: 'teach-neutral-takes' needs a count >= 0");
  CHECK(error_of("teach-wait-step -2\n") == "t.script:1: 'teach-wait-step' needs a count >= 0");
  CHECK(error_of("teach-output\n") == "t.script:1: 'teach-output' needs a path");
  CHECK(error_of("teach-cancel now\n") == "t.script:1: 'teach-cancel' takes no argument");
}

TEST_CASE("Scripts: export-cancel-at takes a share of the export and an optional screenshot",
          "[script]") {
  Result<std::vector<ScriptCommand>> r = parse_script(
      "export-cancel-at 0.4\n"
      "export-cancel-at 0 /tmp/at cancel.png\n",
      "t.script");
  REQUIRE(r.ok());
  REQUIRE(r->size() == 2);
  CHECK((*r)[0].args == std::vector<std::string>{"0.4"});
  CHECK((*r)[1].args == std::vector<std::string>{"0", "/tmp/at cancel.png"});
  auto error_of = [](const std::string& text) {
    Result<std::vector<ScriptCommand>> bad = parse_script(text, "t.script");
    return bad.ok() ? std::string() : bad.error();
  };
  const std::string range =
      "t.script:1: 'export-cancel-at' needs a share of the export from 0 to below 1";
  CHECK(error_of("export-cancel-at 1\n") == range);
  CHECK(error_of("export-cancel-at -0.1\n") == range);
  CHECK(error_of("export-cancel-at\n") ==
        "t.script:1: 'export-cancel-at' needs a number and an optional path");
  CHECK(error_of("export-cancel-at half\n") ==
        "t.script:1: 'export-cancel-at' needs a number and an optional path");
}
