#!/usr/bin/python3
"""Independent reference for the C++ BERT sentence encoder (src/bert/, docs/embeddings.md).

Builds a tiny random MiniLM-shaped BERT (2 layers, hidden 32, 4 heads, intermediate 64) from torch.nn ops and
its own BERT-uncased WordPiece tokenizer (Python's unicodedata), writes it as a Hugging Face folder
(config.json, model.safetensors written by hand, vocab.txt, tokenizer_config.json, sentence_bert_config.json,
1_Pooling/config.json) and the expected tokens and sentence vectors (mean pooling over the attention mask, then
L2 normalisation, as sentence-transformers) into reference.json.

Run with Debian's python3-torch (apt-get install python3-torch):
    /usr/bin/python3 tests/bert/bert_reference.py [--out tests/data/bert-tiny]
Deterministic: the same torch version writes the same files. The C++ test tests/bert/bert_encoder_test.cc
reads them without Python.
"""
import argparse
import json
import math
import os
import struct
import unicodedata

import torch
import torch.nn.functional as F
from torch import nn

HIDDEN, LAYERS, HEADS, INTERMEDIATE, MAX_POSITIONS, TYPES = 32, 2, 4, 64, 64, 2
MAX_SEQ_LENGTH = 40  # sentence_bert_config.json: shorter than MAX_POSITIONS, so its truncation is exercised
EPS = 1e-12
SEED = 20261216

SPECIAL = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]"]
PUNCT = list("!\"#$%&'()*+,-./:;<=>?@[\\]^_`{|}~")
WORDS = ["the", "ball", "was", "huge", "and", "it", "roll", "down", "hill", "don", "stop", "can", "wait",
         "hello", "world", "naive", "cafe", "resume", "cost", "or", "snow", "again", "tab", "null", "un",
         "long", "words", "sentence", "one", "two", "three", "\u4f60", "\u597d"]
CONTINUATIONS = ["##ed", "##ing", "##believ", "##able", "##ll"]
VOCAB = (SPECIAL + PUNCT + [str(d) for d in range(10)] + [chr(c) for c in range(ord("a"), ord("z") + 1)] +
         WORDS + ["##" + chr(c) for c in range(ord("a"), ord("z") + 1)] + ["##" + str(d) for d in range(10)] +
         CONTINUATIONS)

SENTENCES = [
    "The ball was huge.",
    "And it rolled down the hill!",
    "Don't stop, I can't wait.",
    "H\u00e9llo w\u00f6rld, na\u00efve CAF\u00c9 \u2014 R\u00c9SUM\u00c9",
    "It costs $3.14 (or 42%).",
    "\u4f60\u597d, world",
    "snow \u2603 and \u2603\u2603 again",
    "a" * 120 + " long",
    "",
    "\tTabs\u200b and\x00 nulls\r\n",
    "unbelievable rolling balls",
    " ".join(["one two three"] * 15) + " long sentence",
]


# --- tokenizer (BERT-uncased BasicTokenizer + WordPiece, written from the algorithm) -------------------------

def is_whitespace(ch):
    return ch in " \t\n\r" or unicodedata.category(ch) == "Zs"


def is_control(ch):
    return ch not in "\t\n\r" and unicodedata.category(ch).startswith("C")


def is_punctuation(ch):
    cp = ord(ch)
    if 33 <= cp <= 47 or 58 <= cp <= 64 or 91 <= cp <= 96 or 123 <= cp <= 126:
        return True
    return unicodedata.category(ch).startswith("P")


def is_cjk(cp):
    return any(lo <= cp <= hi for lo, hi in [(0x4E00, 0x9FFF), (0x3400, 0x4DBF), (0x20000, 0x2A6DF),
                                             (0x2A700, 0x2B73F), (0x2B740, 0x2B81F), (0x2B820, 0x2CEAF),
                                             (0xF900, 0xFAFF), (0x2F800, 0x2FA1F)])


def basic_tokenize(text):
    out = []
    for ch in text:
        if ord(ch) == 0 or ord(ch) == 0xFFFD or is_control(ch):
            continue
        if is_whitespace(ch):
            out.append(" ")
        elif is_cjk(ord(ch)):
            out.append(" " + ch + " ")
        else:
            out.append(ch)
    text = unicodedata.normalize("NFC", "".join(out))
    words = []
    for token in text.split():
        token = unicodedata.normalize("NFD", token.lower())
        token = "".join(ch for ch in token if unicodedata.category(ch) != "Mn")
        current = ""
        for ch in token:
            if is_punctuation(ch):
                if current:
                    words.append(current)
                words.append(ch)
                current = ""
            else:
                current += ch
        if current:
            words.append(current)
    return " ".join(words).split()


def wordpiece(word, vocab, max_chars=100):
    if len(word) > max_chars:
        return ["[UNK]"]
    pieces, start = [], 0
    while start < len(word):
        end, match = len(word), None
        while end > start:
            candidate = ("##" if start > 0 else "") + word[start:end]
            if candidate in vocab:
                match = candidate
                break
            end -= 1
        if match is None:
            return ["[UNK]"]
        pieces.append(match)
        start = end
    return pieces


def tokenize(text, vocab, max_tokens):
    pieces = [p for w in basic_tokenize(text) for p in wordpiece(w, vocab)]
    pieces = ["[CLS]"] + pieces[:max_tokens - 2] + ["[SEP]"]
    return pieces, [vocab[p] for p in pieces]


# --- model (Hugging Face BertModel layout, post-LN) ----------------------------------------------------------

class Layer(nn.Module):
    def __init__(self):
        super().__init__()
        self.query, self.key, self.value = nn.Linear(HIDDEN, HIDDEN), nn.Linear(HIDDEN, HIDDEN), nn.Linear(HIDDEN, HIDDEN)
        self.attn_out, self.attn_norm = nn.Linear(HIDDEN, HIDDEN), nn.LayerNorm(HIDDEN, eps=EPS)
        self.inter, self.out, self.out_norm = nn.Linear(HIDDEN, INTERMEDIATE), nn.Linear(INTERMEDIATE, HIDDEN), nn.LayerNorm(HIDDEN, eps=EPS)

    def forward(self, x, mask):  # x [B, T, H], mask [B, T] of 0/1
        b, t, _ = x.shape
        dh = HIDDEN // HEADS
        split = lambda y: y.view(b, t, HEADS, dh).transpose(1, 2)  # [B, heads, T, dh]
        q, k, v = split(self.query(x)), split(self.key(x)), split(self.value(x))
        scores = q @ k.transpose(-1, -2) / math.sqrt(dh)
        scores = scores + (1.0 - mask[:, None, None, :].to(x.dtype)) * torch.finfo(x.dtype).min
        context = (scores.softmax(dim=-1) @ v).transpose(1, 2).reshape(b, t, HIDDEN)
        a = self.attn_norm(x + self.attn_out(context))
        return self.out_norm(a + self.out(F.gelu(self.inter(a))))  # F.gelu default: the exact erf form


class Bert(nn.Module):
    def __init__(self, vocab_size):
        super().__init__()
        self.word = nn.Embedding(vocab_size, HIDDEN)
        self.position = nn.Embedding(MAX_POSITIONS, HIDDEN)
        self.token_type = nn.Embedding(TYPES, HIDDEN)
        self.norm = nn.LayerNorm(HIDDEN, eps=EPS)
        self.layers = nn.ModuleList(Layer() for _ in range(LAYERS))

    def forward(self, ids, mask):
        positions = torch.arange(ids.shape[1])[None, :]
        x = self.norm(self.word(ids) + self.position(positions) + self.token_type(torch.zeros_like(ids)))
        for layer in self.layers:
            x = layer(x, mask)
        m = mask[:, :, None].to(x.dtype)
        pooled = (x * m).sum(1) / m.sum(1).clamp(min=1e-9)
        return F.normalize(pooled, p=2, dim=1)


def randomize(model):
    g = torch.Generator().manual_seed(SEED)
    with torch.no_grad():
        for name, p in model.named_parameters():
            if "norm" in name and name.endswith("weight"):
                p.copy_(1.0 + 0.2 * torch.randn(p.shape, generator=g))
            elif name.endswith("bias"):
                p.copy_(0.1 * torch.randn(p.shape, generator=g))
            elif name.startswith(("word", "position", "token_type")):
                p.copy_(torch.randn(p.shape, generator=g))
            else:
                p.copy_(0.3 * torch.randn(p.shape, generator=g))


def hf_state(model):
    """The weights under Hugging Face BertModel names."""
    s = {"embeddings.word_embeddings.weight": model.word.weight,
         "embeddings.position_embeddings.weight": model.position.weight,
         "embeddings.token_type_embeddings.weight": model.token_type.weight,
         "embeddings.LayerNorm.weight": model.norm.weight, "embeddings.LayerNorm.bias": model.norm.bias}
    for i, L in enumerate(model.layers):
        p = f"encoder.layer.{i}."
        for hf, mod in [("attention.self.query", L.query), ("attention.self.key", L.key), ("attention.self.value", L.value),
                        ("attention.output.dense", L.attn_out), ("attention.output.LayerNorm", L.attn_norm),
                        ("intermediate.dense", L.inter), ("output.dense", L.out), ("output.LayerNorm", L.out_norm)]:
            s[p + hf + ".weight"], s[p + hf + ".bias"] = mod.weight, mod.bias
    return {k: v.detach().to(torch.float32).contiguous() for k, v in s.items()}


def write_safetensors(path, tensors):
    """The safetensors layout by hand: u64 LE header size, JSON header, raw little-endian data."""
    header, blobs, offset = {"__metadata__": {"format": "pt"}}, [], 0
    for name in sorted(tensors):
        t = tensors[name]
        if t.dtype == torch.float32:
            dtype, raw = "F32", struct.pack("<%df" % t.numel(), *t.flatten().tolist())
        elif t.dtype == torch.int64:
            dtype, raw = "I64", struct.pack("<%dq" % t.numel(), *t.flatten().tolist())
        else:
            raise ValueError(name)
        header[name] = {"dtype": dtype, "shape": list(t.shape), "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    text = json.dumps(header, separators=(",", ":"))
    text += " " * ((8 - (8 + len(text)) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)) + text.encode() + b"".join(blobs))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "data", "bert-tiny"))
    out = ap.parse_args().out
    os.makedirs(os.path.join(out, "1_Pooling"), exist_ok=True)
    torch.manual_seed(SEED)
    vocab = {tok: i for i, tok in enumerate(VOCAB)}
    assert len(vocab) == len(VOCAB), "duplicate vocabulary entry"
    model = Bert(len(VOCAB))
    randomize(model)
    model.eval()

    tensors = hf_state(model)
    tensors["embeddings.position_ids"] = torch.arange(MAX_POSITIONS, dtype=torch.int64)[None, :]  # as HF saves it
    g = torch.Generator().manual_seed(SEED + 1)
    tensors["pooler.dense.weight"] = torch.randn(HIDDEN, HIDDEN, generator=g)  # unused by sentence-transformers
    tensors["pooler.dense.bias"] = torch.zeros(HIDDEN)
    write_safetensors(os.path.join(out, "model.safetensors"), tensors)
    with open(os.path.join(out, "vocab.txt"), "w", encoding="utf-8") as f:
        f.write("".join(tok + "\n" for tok in VOCAB))
    config = {"architectures": ["BertModel"], "model_type": "bert", "hidden_act": "gelu",
              "hidden_size": HIDDEN, "num_hidden_layers": LAYERS, "num_attention_heads": HEADS,
              "intermediate_size": INTERMEDIATE, "max_position_embeddings": MAX_POSITIONS,
              "type_vocab_size": TYPES, "vocab_size": len(VOCAB), "layer_norm_eps": EPS,
              "position_embedding_type": "absolute", "pad_token_id": 0}
    files = {"config.json": config,
             "tokenizer_config.json": {"do_lower_case": True, "strip_accents": None, "tokenize_chinese_chars": True,
                                       "unk_token": "[UNK]", "cls_token": "[CLS]", "sep_token": "[SEP]",
                                       "pad_token": "[PAD]", "mask_token": "[MASK]", "model_max_length": 512,
                                       "tokenizer_class": "BertTokenizer"},
             "sentence_bert_config.json": {"max_seq_length": MAX_SEQ_LENGTH, "do_lower_case": False},
             "1_Pooling/config.json": {"word_embedding_dimension": HIDDEN, "pooling_mode_cls_token": False,
                                       "pooling_mode_mean_tokens": True, "pooling_mode_max_tokens": False,
                                       "pooling_mode_mean_sqrt_len_tokens": False}}
    for name, content in files.items():
        with open(os.path.join(out, name), "w") as f:
            json.dump(content, f, indent=2)
            f.write("\n")

    # Every sentence in one padded batch with its attention mask (as sentence-transformers runs them), in float64
    # from the float32 weights; the float32 batch and one-sentence-at-a-time runs must agree with it.
    tokenized = [tokenize(s, vocab, MAX_SEQ_LENGTH) for s in SENTENCES]
    longest = max(len(ids) for _, ids in tokenized)
    ids = torch.tensor([ids + [0] * (longest - len(ids)) for _, ids in tokenized])
    mask = torch.tensor([[1] * len(ids) + [0] * (longest - len(ids)) for _, ids in tokenized])
    with torch.no_grad():
        reference = model.double()(ids, mask)
        model.float()
        batch32 = model(ids, mask).double()
        single = torch.cat([model(torch.tensor([i]), torch.ones(1, len(i), dtype=torch.long)) for _, i in tokenized]).double()
    print("float32 batch vs float64: max |diff| = %.2e" % (batch32 - reference).abs().max().item())
    print("float32 unpadded vs float64: max |diff| = %.2e" % (single - reference).abs().max().item())
    assert (single - reference).abs().max().item() < 1e-5

    result = {"generator": "tests/bert/bert_reference.py", "torch": torch.__version__, "seed": SEED,
              "max_seq_length": MAX_SEQ_LENGTH,
              "note": "embedding: float64 forward of the float32 weights, padded batch with attention mask",
              "sentences": [{"text": s, "tokens": pieces, "ids": i, "embedding": [round(v, 9) for v in reference[n].tolist()]}
                            for n, (s, (pieces, i)) in enumerate(zip(SENTENCES, tokenized))]}
    with open(os.path.join(out, "reference.json"), "w", encoding="utf-8") as f:
        json.dump(result, f, indent=1, ensure_ascii=True)
        f.write("\n")
    for s, (pieces, _) in zip(SENTENCES, tokenized):
        print(repr(s[:40]), "->", " ".join(pieces)[:100])


if __name__ == "__main__":
    main()
