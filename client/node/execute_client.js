#!/usr/bin/env node
// Example Node.js robot controller: one closed-loop session on the planner's ExecutionService,
// like client/python/robot_controller.py. The robot is simulated: its true world is a task in a
// symbolizer-sim service (--sim), stepped by action name and rendered as the observation the
// controller reports; --slip-step N makes the action of step N have no effect. Prints a line per
// step on stderr and a JSON summary on stdout:
//
//   node client/node/execute_client.js --planner 127.0.0.1:50051 --sim 127.0.0.1:50052 \
//       --domain ../shared/data/pddlgym/blocks.pddl \
//       --problem ../shared/data/pddlgym/blocks/problem1.pddl --slip-step 0
//
// Exit code: 0 the goal truly holds at the end, 1 it does not, 2 bad input or error.
'use strict';

const fs = require('fs');
const path = require('path');
const {loadPackage, grpcCodeName, deadlineAfter} = require('./plan_client');

function parseArgs(argv) {
  const args = {
    planner: '127.0.0.1:50051', sim: '127.0.0.1:50052',
    'proto-dir': path.join(__dirname, '..', '..', 'proto'),
    domain: '', problem: '', world: 'pddl', 'slip-step': '-1', timeout: '120',
  };
  for (let i = 0; i < argv.length; i += 2) {
    const name = argv[i].replace(/^--/, '');
    if (!argv[i].startsWith('--') || !(name in args) || i + 1 >= argv.length) {
      console.error(`execute_client: bad argument '${argv[i]}'`);
      return null;
    }
    args[name] = argv[i + 1];
  }
  if (!args.domain || !args.problem) {
    console.error('execute_client: --domain and --problem are required');
    return null;
  }
  return args;
}

function unary(stub, method, request, timeout) {
  return new Promise((resolve, reject) => {
    stub[method](request, {deadline: deadlineAfter(timeout)}, (err, reply) => {
      if (err) return reject(err);
      resolve(reply);
    });
  });
}

// One Execute stream: send() writes a request and resolves with the next response.
class Session {
  constructor(stub, timeout) {
    this.call = stub.Execute({deadline: deadlineAfter(timeout)});
    this.waiting = [];
    this.call.on('data', (response) => this.waiting.shift().resolve(response));
    this.call.on('error', (err) => { for (const w of this.waiting.splice(0)) w.reject(err); });
    this.call.on('end', () => {
      for (const w of this.waiting.splice(0)) w.reject(new Error('stream ended'));
    });
  }
  send(request) {
    return new Promise((resolve, reject) => {
      this.waiting.push({resolve, reject});
      this.call.write(request);
    });
  }
  close() { this.call.end(); }
}

function goalHolds(info, state) {
  const bits = state.bits;
  const has = (i) => (i >> 3) < bits.length && ((bits[i >> 3] >> (i & 7)) & 1) === 1;
  return info.goal.every((g) => has(g.atom) === g.positive);
}

const atomText = (name, args) => `(${[name, ...args].join(' ')})`;

async function main(argv) {
  const args = parseArgs(argv);
  if (args === null) return 2;
  let domain;
  let problem;
  let grpc;
  let pkg;
  try {
    domain = fs.readFileSync(args.domain, 'utf8');
    problem = fs.readFileSync(args.problem, 'utf8');
    grpc = require('@grpc/grpc-js');
    pkg = loadPackage(args['proto-dir'],
                      ['symbolizer/v1/execution.proto', 'symbolizer/v1/simulator.proto']);
  } catch (e) {
    console.error(`execute_client: ${e.message}`);
    return 2;
  }
  const v1 = pkg.symbolizer.v1;
  const timeout = Number(args.timeout);
  const slipStep = Number(args['slip-step']);
  const spec = {world: args.world, domain_pddl: domain, problem_pddl: problem};
  const robot = new v1.SimulatorService(args.sim, grpc.credentials.createInsecure());
  const planner = new v1.ExecutionService(args.planner, grpc.credentials.createInsecure());
  const session = new Session(planner, timeout);
  let summary;
  let info;
  let state;
  try {
    info = (await unary(robot, 'Reset', {spec}, timeout)).info;
    state = info.initial;
    let response = await session.send({start: {plan: {world: args.world, domain_pddl: domain,
                                                      problem_pddl: problem}}});
    console.error(`plan: ${response.plan ? response.plan.actions.length : 0} actions`);
    let executed = 0;
    while (response.status === 'SESSION_STATUS_RUNNING') {
      const action = response.next_action;
      if (response.step !== slipStep) {
        const stepped = await unary(robot, 'Step', {spec, state, action}, timeout);
        if (stepped.applicable) state = stepped.next;
      }
      ++executed;
      const seen = (await unary(robot, 'Render', {spec, state}, timeout)).observation;
      const step = response.step;
      response = await session.send({report: {step, observation: seen}});
      let line = `step ${step}: ${atomText(action.name, action.args)}`;
      const d = response.divergence || {missing: [], unexpected: []};
      const diverged = [...d.missing, ...d.unexpected];
      if (diverged.length > 0) {
        line += '  divergence: ' + diverged.map((a) => atomText(a.predicate, a.args)).join(' ');
      }
      if (response.replanned) line += `  replanned: ${response.plan.actions.length} actions`;
      console.error(line);
    }
    summary = {status: response.status, reason: response.reason, actions_executed: executed,
               replans: response.replans, goal_truly_holds: goalHolds(info, state)};
  } catch (e) {
    const what = typeof e.code === 'number' ? `${grpcCodeName(grpc, e.code)}: ${e.details}`
                                            : e.message;
    console.error(`execute_client: ${what}`);
    return 2;
  } finally {
    session.close();
    robot.close();
    planner.close();
  }
  console.log(JSON.stringify(summary, null, 2));
  return summary.goal_truly_holds ? 0 : 1;
}

if (require.main === module) {
  main(process.argv.slice(2)).then((code) => { process.exitCode = code; });
}
