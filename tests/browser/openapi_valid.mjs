// docs/openapi.json against the OpenAPI 3.0 schema, with a real validator
// (@seriousme/openapi-schema-validator, ajv underneath): a document that code generators and
// gateways reject is a broken contract even when our own route test passes.
//   node tests/browser/openapi_valid.mjs docs/openapi.json
import { readFile } from "node:fs/promises";
import { Validator } from "@seriousme/openapi-schema-validator";

const file = process.argv[2];
const document = JSON.parse(await readFile(file, "utf8"));
const validator = new Validator();
const result = await validator.validate(document);
if (!result.valid) {
  console.error(`${file}: not a valid OpenAPI ${document.openapi} document:`);
  console.error(JSON.stringify(result.errors, null, 1));
  process.exit(1);
}
// Every $ref resolves (resolveRefs throws on a dangling one).
validator.resolveRefs();
console.log(`${file}: valid OpenAPI ${validator.version}`);
