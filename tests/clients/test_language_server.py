"""`shoal lsp` driven over stdio by a real LSP client (pytest-lsp, on pygls), with the
capabilities Neovim announces.

Each test opens shipped species as an editor would (the text sent in `didOpen`), and
nothing is ever written to disk: edits come back as workspace edits, applied here.
"""

import json
import re
import sys
import tomllib

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

from conftest import ROOT, shoal_binary

NEON = ROOT / "species" / "neon_tetra.toml"
FEEDING = ROOT / "species" / "neon_tetra_feeding.toml"


@pytest_lsp.fixture(config=ClientServerConfig(server_command=[shoal_binary(), "lsp"]))
async def client(lsp_client: LanguageClient):
    params = types.InitializeParams(
        capabilities=client_capabilities("neovim"),
        root_uri=ROOT.as_uri(),
    )
    await lsp_client.initialize_session(params)
    yield
    await lsp_client.shutdown_session()


def open_text(client: LanguageClient, path, text=None) -> str:
    text = path.read_text() if text is None else text
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(
                uri=path.as_uri(), language_id="toml", version=1, text=text
            )
        )
    )
    return text


def position_of(text: str, needle: str, offset_in_needle: int = 0) -> types.Position:
    """The position of `needle`'s first character (plus `offset_in_needle`)."""
    at = text.index(needle) + offset_in_needle
    line = text.count("\n", 0, at)
    column = at - (text.rfind("\n", 0, at) + 1)
    return types.Position(line=line, character=column)


async def diagnostics_for(client: LanguageClient, uri: str):
    """Waits for the next diagnostics of `uri`."""
    for _ in range(20):
        await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        if uri in client.diagnostics:
            return client.diagnostics.pop(uri)
    raise AssertionError(f"no diagnostics for {uri}")


async def test_diagnostics_follow_a_change_with_no_save(client: LanguageClient):
    uri = NEON.as_uri()
    text = open_text(client, NEON)
    assert list(await diagnostics_for(client, uri)) == []
    broken = text.replace('to = "flee"', 'to = "fle"', 1)
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=broken)],
        )
    )
    found = await diagnostics_for(client, uri)
    unknown = [d for d in found if d.code == "unknown-state"]
    assert unknown, found
    at = position_of(broken, '"fle"')
    assert unknown[0].range.start.line == at.line
    assert unknown[0].severity == types.DiagnosticSeverity.Error
    assert "fle" in unknown[0].message


async def test_completion_inside_an_open_to_string_lists_the_states(client: LanguageClient):
    text = NEON.read_text()
    half = text.replace('to = "flee"', 'to = "', 1)
    open_text(client, NEON, half)
    at = position_of(half, 'to = "\n', len('to = "'))
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=NEON.as_uri()), position=at
        )
    )
    items = result.items if hasattr(result, "items") else result
    labels = {i.label for i in items}
    states = set(tomllib.loads(text)["states"])
    assert states <= labels, labels
    assert "any" not in labels, "`to` cannot be `any`"


async def test_definition_of_a_state_is_its_table_here_and_across_extends(client: LanguageClient):
    text = open_text(client, NEON)
    use = position_of(text, 'to = "school"', len('to = "'))
    found = await client.text_document_definition_async(
        types.DefinitionParams(
            text_document=types.TextDocumentIdentifier(uri=NEON.as_uri()), position=use
        )
    )
    location = found if isinstance(found, types.Location) else found[0]
    assert location.uri == NEON.as_uri()
    line = text.splitlines()[location.range.start.line]
    assert line == "[states.school]", line

    feeding = open_text(client, FEEDING)
    inherited = position_of(feeding, 'from = "school"', len('from = "'))
    found = await client.text_document_definition_async(
        types.DefinitionParams(
            text_document=types.TextDocumentIdentifier(uri=FEEDING.as_uri()),
            position=inherited,
        )
    )
    location = found if isinstance(found, types.Location) else found[0]
    assert location.uri == NEON.as_uri(), location.uri
    assert text.splitlines()[location.range.start.line] == "[states.school]"


def apply(text: str, edits) -> str:
    """Applies text edits (non-overlapping), last first so offsets hold."""
    lines = text.split("\n")
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line) + 1)

    def offset(p):
        return starts[p.line] + p.character

    for e in sorted(edits, key=lambda e: offset(e.range.start), reverse=True):
        text = text[: offset(e.range.start)] + e.new_text + text[offset(e.range.end) :]
    return text


async def test_rename_a_state_edits_every_use_and_nothing_else(client: LanguageClient):
    text = open_text(client, NEON)
    at = position_of(text, "[states.flee]", len("[states."))
    edit = await client.text_document_rename_async(
        types.RenameParams(
            text_document=types.TextDocumentIdentifier(uri=NEON.as_uri()),
            position=at,
            new_name="bolt",
        )
    )
    assert "bolt" not in text
    renamed = apply(text, edit.changes[NEON.as_uri()])
    # Only names changed: putting the old name back gives the file byte for byte, so
    # comments, layout and every other word (the comments' "flee") are as they were.
    assert renamed.replace("bolt", "flee") == text
    before, after = tomllib.loads(text), tomllib.loads(renamed)
    assert "flee" not in after["states"] and "bolt" in after["states"]
    for old, new in zip(before["transitions"], after["transitions"]):
        for key in ("from", "to"):
            assert new[key] == ("bolt" if old[key] == "flee" else old[key])
    uses = len(re.findall(r'^(?:from|to|initial|parent|initial_state) = "flee"', text, re.M)) + 1
    assert len(edit.changes[NEON.as_uri()]) == uses


async def test_hover_on_a_key_shows_its_reference_text(client: LanguageClient):
    text = open_text(client, NEON)
    at = position_of(text, "cruise_speed", 2)
    hover = await client.text_document_hover_async(
        types.HoverParams(text_document=types.TextDocumentIdentifier(uri=NEON.as_uri()), position=at)
    )
    schema = json.loads((ROOT / "schema" / "species.schema.json").read_text())
    body = schema["definitions"]["Body"]["properties"]["cruise_speed"]["description"]
    shown = " ".join(hover.contents.value.split())
    assert " ".join(body.split()) in shown, shown


async def test_rename_refuses_a_name_that_is_taken(client: LanguageClient):
    text = open_text(client, NEON)
    at = position_of(text, "[states.flee]", len("[states."))
    with pytest.raises(Exception, match="already a state named `school`"):
        await client.text_document_rename_async(
            types.RenameParams(
                text_document=types.TextDocumentIdentifier(uri=NEON.as_uri()),
                position=at,
                new_name="school",
            )
        )


async def test_a_parents_findings_are_shown_in_the_parent_and_at_extends(client: LanguageClient, tmp_path):
    (tmp_path / "shoal.toml").write_text("")
    parent = tmp_path / "base.toml"
    parent.write_text(NEON.read_text().replace("cruise_speed", "cruise_sped").replace(
        'model = "../assets/neon_tetra.glb"', ""))
    child = tmp_path / "variant.toml"
    text = 'extends = "base.toml"\nname = "variant"\n'
    child.write_text(text)
    open_text(client, child, text)
    seen = {}
    for _ in range(10):
        await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        seen.update(client.diagnostics)
        if parent.as_uri() in seen and child.as_uri() in seen:
            break
    assert any(d.code == "unknown-key" for d in seen[parent.as_uri()]), seen
    own = seen[child.as_uri()]
    assert any(d.code == "invalid-parent" and d.range.start.line == 0 for d in own), own


async def test_a_scene_being_edited_is_checked_with_its_species(client: LanguageClient):
    scene = ROOT / "species" / "scenes" / "default.toml"
    text = scene.read_text().replace('"../neon_tetra.toml"', '"../neon_tetraa.toml"', 1)
    assert "neon_tetraa" in text
    open_text(client, scene, text)
    found = await diagnostics_for(client, scene.as_uri())
    missing = [d for d in found if d.code == "missing-species"]
    assert missing, found
    assert missing[0].range.start.line == position_of(text, "neon_tetraa").line


async def test_closing_a_file_clears_its_diagnostics(client: LanguageClient):
    uri = NEON.as_uri()
    open_text(client, NEON, NEON.read_text().replace("radius = 0.15", "radius = -5", 1))
    assert list(await diagnostics_for(client, uri)), "the negative radius is reported"
    client.text_document_did_close(
        types.DidCloseTextDocumentParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    assert list(await diagnostics_for(client, uri)) == []


async def test_completion_offers_the_names_a_variant_inherits(client: LanguageClient):
    cardinal = ROOT / "species" / "cardinal_tetra.toml"
    text = cardinal.read_text() + '\n[[transitions]]\nfrom = "any"\nto = "'
    open_text(client, cardinal, text)
    lines = text.split("\n")
    at = types.Position(line=len(lines) - 1, character=len(lines[-1]))
    result = await client.text_document_completion_async(
        types.CompletionParams(text_document=types.TextDocumentIdentifier(uri=cardinal.as_uri()), position=at)
    )
    items = result.items if hasattr(result, "items") else result
    assert {"wander", "school", "flee"} <= {i.label for i in items}


RUMMY = ROOT / "species" / "schooling" / "rummy_nose_tetra.toml"


async def test_a_burst_coast_gait_completes_its_keys_and_a_slow_kick_is_an_error(client: LanguageClient):
    text = RUMMY.read_text()
    # `[body.gait]` without its `glide_tau`, the cursor on an empty line after `kind`.
    glide = next(line for line in text.splitlines(keepends=True) if line.startswith("glide_tau"))
    half = text.replace(glide, "", 1).replace('kind = "burst_coast"\n', 'kind = "burst_coast"\n\n', 1)
    open_text(client, RUMMY, half)
    at = position_of(half, 'kind = "burst_coast"\n\n', len('kind = "burst_coast"\n'))
    result = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=RUMMY.as_uri()), position=at
        )
    )
    items = result.items if hasattr(result, "items") else result
    labels = {i.label for i in items}
    assert "glide_tau" in labels, labels
    assert "kick_speed" not in labels, "a key already written is not offered again"
    slow = text.replace("min_speed = 0.01", "min_speed = 0.2", 1)
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=RUMMY.as_uri(), version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=slow)],
        )
    )
    for _ in range(5):
        order = [d for d in await diagnostics_for(client, RUMMY.as_uri()) if d.code == "gait-order"]
        if order:
            break
    assert order, "no gait-order error for a kick slower than the glide's floor"
    assert order[0].range.start.line == position_of(slow, "kick_speed =").line


GUPPY = ROOT / "species" / "guppy.toml"
VARIED = ROOT / "species" / "schooling" / "varied.toml"


async def complete_at_end(client: LanguageClient, path, text: str) -> set[str]:
    open_text(client, path, text)
    lines = text.split("\n")
    at = types.Position(line=len(lines) - 1, character=len(lines[-1]))
    result = await client.text_document_completion_async(
        types.CompletionParams(text_document=types.TextDocumentIdentifier(uri=path.as_uri()), position=at)
    )
    items = result.items if hasattr(result, "items") else result
    return {i.label for i in items}


async def test_completion_offers_only_what_the_validator_accepts(client: LanguageClient):
    text = GUPPY.read_text()
    # `heard(`: the events the guppy names (it emits and waits for `alarm`).
    heard = await complete_at_end(client, GUPPY, text + '\n[guards]\nnear_alarm = "heard(')
    assert "alarm" in heard, heard
    assert not heard & {"caught", "lost_target", "predator"}, heard
    # A `source` behaviour's `event`: events fish emit, and `kin_eaten`.
    source = await complete_at_end(
        client, GUPPY, text + '\n[behaviours.toward]\nkind = "source"\nevent = "'
    )
    assert {"alarm", "kin_eaten"} <= source, source
    assert "caught" not in source, "a built-in event with no origin"
    # `visible(`: the tags of `perception.sees`, not the species' own.
    visible = await complete_at_end(client, GUPPY, text + '\n[guards]\nnear = "visible(')
    assert visible == {"predator", "kin", "food"}, visible
    # A flee's `from = [`: the same.
    flee = await complete_at_end(
        client, GUPPY, text + '\n[behaviours.run]\nkind = "flee"\nfrom = ["'
    )
    assert flee == {"predator", "kin", "food"}, flee


async def test_hover_explains_a_distribution_and_says_a_key_is_drawn(client: LanguageClient):
    text = open_text(client, VARIED)
    uri = types.TextDocumentIdentifier(uri=VARIED.as_uri())
    sd = await client.text_document_hover_async(
        types.HoverParams(text_document=uri, position=position_of(text, "sd = 0.4"))
    )
    assert sd is not None and "standard deviation" in sd.contents.value, sd
    assert "body.cruise_speed" in sd.contents.value, sd.contents.value
    key = await client.text_document_hover_async(
        types.HoverParams(text_document=uri, position=position_of(text, "cruise_speed = {"))
    )
    assert key is not None and "Drawn once for each fish" in key.contents.value, key
    assert "{ mean = 3.0, sd = 0.4 }" in key.contents.value, key.contents.value
