# Simulator replicas: stateless (every request carries its state), so they scale freely. The
# headless Service gives the planner one DNS name that resolves to every ready replica; the HPA
# adds replicas when CPU is busy (Expand is CPU bound).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: symbolizer-sim
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-sim}
  template:
    metadata:
      labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9092"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: sim
          image: symbolizer:latest
          imagePullPolicy: IfNotPresent
          command: ["symbolizer-sim"]
          args: ["--listen", "0.0.0.0:50052", "--cache_capacity", "64",
                 "--metrics_listen", "0.0.0.0:9092",
                 "--shutdown_grace_seconds", "20"]
          ports:
            - {name: grpc, containerPort: 50052, protocol: TCP}
            - {name: metrics, containerPort: 9092, protocol: TCP}
          readinessProbe:
            grpc: {port: 50052, service: symbolizer.v1.SimulatorService}
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50052}
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: {cpu: 500m, memory: 256Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - {name: tmp, emptyDir: {}}
---
apiVersion: v1
kind: Service
metadata:
  name: symbolizer-sim
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
spec:
  clusterIP: None  # headless: DNS returns every ready replica, the planner spreads over them
  publishNotReadyAddresses: false
  selector: {app.kubernetes.io/name: symbolizer-sim}
  ports:
    - {name: grpc, port: 50052, targetPort: grpc, protocol: TCP}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: symbolizer-sim
  namespace: symbolizer
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: symbolizer-sim}
  minReplicas: 2
  maxReplicas: 8
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
